import numpy as np

from hilbench.sim.recorder import Recorder


def test_rows_survive_growth_and_late_columns_are_backfilled() -> None:
    rec = Recorder(capacity=16)
    for i in range(100):
        row = {"t": i * 0.1, "truth.north": float(i)}
        if i >= 60:
            row["cs.alarm.hipap_lost"] = 1.0
        rec.record(row, text={"cs.mode": "dp"} if i >= 50 else None)
    df = rec.frame()
    assert len(df) == 100
    assert df.columns[0] == "t"
    np.testing.assert_array_equal(df["truth.north"].to_numpy(), np.arange(100.0))
    assert df["cs.alarm.hipap_lost"].iloc[:60].isna().all()
    assert (df["cs.alarm.hipap_lost"].iloc[60:] == 1.0).all()
    assert df["cs.mode"].iloc[49] == "" and df["cs.mode"].iloc[50] == "dp"
    assert rec.last()["truth.north"] == 99.0
