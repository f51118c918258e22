import re

from occsim.scenarios.catalogue import builtin_network, builtin_networks, networks_dir
from occsim.scenarios.netbuild import build_all, network_names, sources_dir, strip_generated_header


def test_packaged_networks_match_a_fresh_netconvert_build_of_the_sources(tmp_path):
    assert network_names() == ["blind_summit", "highway", "overtake", "t_junction", "urban_grid"]
    built = build_all(out_root=tmp_path)
    assert len(built) == 5
    for path in built:
        packaged = networks_dir() / path.parent.name / path.name
        fresh = strip_generated_header(path.read_text())
        assert fresh == strip_generated_header(packaged.read_text()), f"{path.name} differs from a rebuild"
        if path.parent.name != "highway":    # the highway is one carriageway
            assert "<neigh lane=" in fresh   # opposite lanes share the centre line


def test_the_package_holds_only_built_networks_and_the_checkout_only_sources():
    assert builtin_networks() == network_names()
    for name in builtin_networks():
        assert not list((networks_dir() / name).glob("*.nod.xml"))
        assert not list((sources_dir() / name).glob("*.net.xml"))


def test_every_sumocfg_names_its_files_relative_to_itself_so_it_opens_in_sumo_gui():
    for name in builtin_networks():
        cfg = networks_dir() / name / f"{name}.sumocfg"
        values = re.findall(r'value="([^"]*)"', cfg.read_text())
        assert values and not any(v.startswith("/") for v in values)
        net, additional = builtin_network(name)
        assert net.parent == cfg.parent.resolve() and all(p.parent == cfg.parent.resolve() for p in additional)
