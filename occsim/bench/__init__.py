"""The benchmark suite behind ``occsim bench`` (docs/DESIGN.md §6.3): visibility, hidden set,
PlanSafe, replanning, real-time factors, harness overhead and batch throughput."""
