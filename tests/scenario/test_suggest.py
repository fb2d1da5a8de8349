"""'did you mean' names the intended key or signal: typos, and words in another order."""

from pathlib import Path

from hilbench.scenario.loader import validate_paths
from hilbench.scenario.suggest import similar_names

ALARMS = ["cs.alarm.sensor_lost_dvl", "cs.alarm.sensor_lost_imu", "cs.alarm.hipap_lost"]


def test_a_name_with_its_words_in_another_order_is_found_first() -> None:
    assert similar_names("cs.alarm.dvl_lost", ALARMS)[0] == "cs.alarm.sensor_lost_dvl"
    assert similar_names("truth.noth", ["truth.north", "truth.down"])[0] == "truth.north"
    assert similar_names("zzz", ALARMS) == []


def test_a_misspelt_key_gets_the_key_it_meant_at_its_line(tmp_path: Path) -> None:
    case = tmp_path / "typo.yaml"
    case.write_text(
        "id: x\ntitle: t\nvessel: minerva-kirkeby-master\nduraton: 5 s\ncriteria:\n"
        "  - name: a\n    expect: max(truth.north) < 1 m\n    marginl: 0.5 m\n"
    )
    text = "\n".join(str(p) for p in validate_paths([case]))
    assert f"{case}:4:1: duraton: unknown key; did you mean duration?" in text
    assert f"{case}:8:5: criteria[0].marginl: unknown key; did you mean marginal?" in text
