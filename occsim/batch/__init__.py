"""Experiment grids and their runners (docs/DESIGN.md §6.2): a grid of scenarios x planners x
seeds x sweeps, run in worker processes or on Dask, journalled so that a killed batch resumes
with every run exactly once, and written atomically as a runs table."""
