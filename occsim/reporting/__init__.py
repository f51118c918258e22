"""Tables, findings and figures from runs tables and traces (docs/DESIGN.md §6.2), and the
paper job that reproduces the paper's scenarios into results/paper/."""
