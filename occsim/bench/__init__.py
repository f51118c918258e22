"""The benchmark suite behind ``occsim bench`` (docs/DESIGN.md §6.3): visibility, hidden set,
PlanSafe, replanning, real-time factors, harness overhead, the per-tick time budget (``budget``),
scaling curves (``scaling``), peak memory (``memory``) and batch throughput."""
