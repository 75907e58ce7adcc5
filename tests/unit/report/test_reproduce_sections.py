"""``reproduce()``'s sections (report.reproduce._sections) on stand-in builders: every
section is computed on the paper's Table 1 pair."""

from __future__ import annotations


from geardyn.parameters.paper import table1_pair
from geardyn.report import reproduce as rp
from geardyn.report.comparison import Row, Section

#: The builders that take the gear pair first (the readings study builds its own Table 1 pair).
ON_THE_PAIR = ("geometry_section", "stiffness_section", "load_sharing_section", "friction_section", "table2_section",
               "switching_section", "cases_section", "transient_section", "boundary_section", "bifurcation_sections",
               "table7_map_section")


def test_every_section_is_computed_on_the_table_1_pair(monkeypatch, tmp_path):
    pairs = {}

    def stand_in(name):
        def build(pair, *args):
            pairs[name] = pair
            return Section(name, name, "", [Row("t", name, 1.0, "1")])
        return build

    for name in ON_THE_PAIR:
        monkeypatch.setattr(rp, name, stand_in(name))
    monkeypatch.setattr(rp, "study", lambda quick, store, progress: [])
    monkeypatch.setattr(rp, "readings_section", lambda records, quick: Section("readings", "readings", ""))
    for _, build in rp._sections(True, tmp_path / "store", lambda name: None):
        build()
    assert set(pairs) == set(ON_THE_PAIR)
    table1 = table1_pair()
    assert all(p == table1 for p in pairs.values()), [n for n, p in pairs.items() if p != table1]
