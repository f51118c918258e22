"""One episode: the Sense -> Plan -> Act loop over a SUMO harness (docs/DESIGN.md §3.4),
the sensing that turns a snapshot into what the ego knows, the typed trace rows and the
summary metrics. Nothing is imported here; import the modules directly."""
