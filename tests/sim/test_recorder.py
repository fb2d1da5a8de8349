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


def test_rows_match_a_plain_table_whatever_the_key_order_and_blocks() -> None:
    # rows whose keys come and go and change order, across several conversion blocks: every
    # cell is what that row said, NaN where it said nothing; last() is the newest row
    rec = Recorder(capacity=16)
    rng = np.random.default_rng(5)
    names = ["t", "a", "b", "c", "d"]
    expected: dict[str, list[float]] = {n: [] for n in names}
    for i in range(200):
        keys = ["t", *[n for n in names[1:] if rng.random() < 0.7]]
        if i % 37 == 0:
            keys = keys[:1] + keys[1:][::-1]  # same keys, another order
        row = {k: float(rng.normal()) if k != "t" else float(i) for k in keys}
        rec.record(row)
        for n in names:
            expected[n].append(row.get(n, np.nan))
        if i in (15, 16, 100, 199):  # at and around a block boundary
            latest = rec.last()
            assert all(latest[k] == v for k, v in row.items())
            assert all(np.isnan(latest[n]) for n in names if n not in row and n in latest)
    df = rec.frame()
    assert list(df.columns) == ["t", "a", "b", "c", "d"]
    for n in names:
        np.testing.assert_array_equal(df[n].to_numpy(), np.array(expected[n]))
