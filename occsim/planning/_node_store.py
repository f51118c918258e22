"""The compiled search's node store (``_astar_kernel``): one row per node, float columns
``F_*`` and integer columns ``I_*``, shared with the planners' node checks
(``_node_checks``)."""

# float columns: route Frenet state [m], [m/s], time [s], cost so far [m], the edge's
# accelerations into the node [m/s^2]
F_S, F_L, F_V, F_VL, F_T, F_G, F_ALON, F_ALAT = range(8)
N_F = 8
# integer columns: depth, parent row (-1 for the root), checked (0/1), duplicate key
# (``lattice.node_key``: s, l, v_lon, v_lat on the lattice's resolutions)
I_K, I_PARENT, I_CHECKED, I_KS, I_KL, I_KV, I_KVL = range(7)
N_I = 7
