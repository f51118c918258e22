"""The adversarial campaign (docs/DESIGN.md §6.4): pursuers sampled over the hidden set, run
by every planner as paired episodes, the falsification search for the closest approach, and
replayable scenario files for every collision."""
