"""The hidden-set tracker (docs/DESIGN.md §1.4): per lane of interest, the intervals where an
unseen vehicle may be and the bound on its speed, propagated with the ODD and cut by each
observation. Nothing is imported or compiled here; import the modules directly."""
