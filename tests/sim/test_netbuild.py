from occsim.sim.netbuild import build_all, nets_dir, network_names, strip_generated_header


def test_committed_networks_match_a_fresh_netconvert_build(tmp_path):
    assert network_names() == ["blind_summit", "overtake", "t_junction"]
    built = build_all(out_root=tmp_path)
    assert len(built) == 3
    for path in built:
        committed = nets_dir() / path.parent.name / path.name
        fresh = strip_generated_header(path.read_text())
        assert fresh == strip_generated_header(committed.read_text()), f"{path.name} differs from a rebuild"
        assert "<neigh lane=" in fresh   # opposite lanes share the centre line
