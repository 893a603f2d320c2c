"""The grading criteria a teacher may replace: the packaged defaults as the YAML file states
them (read again with plain PyYAML), and every malformed file refused in one line naming
the file and what is wrong."""

import pytest
import yaml

from ins_sim.exceptions import InputError
from ins_sim.practicum import criteria


def test_the_defaults_are_the_packaged_file():
    plain = yaml.safe_load(criteria.DEFAULT_PATH.read_text(encoding="utf-8"))
    loaded = criteria.load_criteria()
    assert loaded.source == "default"
    assert [c.name for c in loaded.items] == list(plain) == list(criteria.CRITERIA)
    for c in loaded.items:
        given = plain[c.name]
        if c.name == "coverage":
            assert (c.factor, c.margin) == (0.0, given["max_gap_s"])
        else:
            assert c.factor == given["factor"]
            assert c.margin == given[criteria.MARGIN_KEYS[c.unit]]
    assert [c.name for c in loaded.applicable(4)] == list(criteria.CRITERIA)[:5]


@pytest.mark.parametrize(
    "text, words",
    [
        ("horizontal_end: &a {factor: 1, margin_m: 2}\nvertical_end: *a\n", "aliases"),
        ("coverage: {max_gap_s: 1}\ncoverage: {max_gap_s: 2}\n", "given twice"),
        ("horizontal_error: {factor: 1, margin_m: 2}\n", "unknown criterion 'horizontal_error'"),
        (
            "horizontal_end: {factor: 1, margin_m: 2, scale: 3}\n",
            "unknown key horizontal_end.scale",
        ),
        (
            "horizontal_end: {factor: 1, margin_km: 2}\n",
            "wrong unit; expected horizontal_end.margin_m",
        ),
        ("vertical_end: {factor: -1, margin_m: 2}\n", "outside [0, 1000]"),
        ("coverage: {max_gap_s: .nan}\n", ".nan is not a finite number"),
        ("coverage: 10\n", "expected a mapping"),
        ("{}\n", "no criterion"),
    ],
    ids=["alias", "twice", "unknown", "unknown-key", "unit", "negative", "nan", "scalar", "empty"],
)
def test_a_malformed_file_is_refused(tmp_path, text, words):
    path = tmp_path / "criteria.yaml"
    path.write_text(text)
    with pytest.raises(InputError) as caught:
        criteria.load_criteria(path)
    assert str(caught.value).startswith(str(path)) and words in str(caught.value)


def test_a_bound_is_factor_times_base_plus_margin():
    c = criteria.Criterion("horizontal_end", 2.0, 20.0)
    assert c.judge(47.9, 14.0)["pass"] and not c.judge(48.1, 14.0)["pass"]
    assert c.judge(48.0, 14.0)["bound"] == 48.0
    assert c.judge(None, 14.0) | {"what": None} == {
        "name": "horizontal_end",
        "what": None,
        "value": None,
        "bound": 48.0,
        "unit": "m",
        "pass": False,
        "factor": 2.0,
        "base": 14.0,
        "margin": 20.0,
    }
