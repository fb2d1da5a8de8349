"""Which log columns a plot reads: documented name patterns, first match wins.

The rooms that write the log (sim, sensors, control) name columns by what they are
(`truth.north`, `sensor.hipap.north`, `cs.estimate.north`...). A few synonyms are in use
while those rooms settle, so every role below lists its candidates in order of preference.
A plot looks each role up with `find`; a role with no column is simply left out of the plot,
and a plot with nothing to draw is skipped with a note in the report.

Roles for a degree of freedom `q` in north, east, down, yaw, u, v, w, r, where `q` may also
be spelled by its alias (down: depth; yaw: heading, psi):

    setpoint   cmd.setpoint.<q>  (the operator's command)
    desired    cs.signal.desired.<q>, cs.setpoint.<q>, cs.desired.<q>, cs.reference.<q>,
               cs.eta_d.<q>, cs.nu_d.<q>  (the control system's reference)
    estimated  cs.estimate.<q>, cs.eta_hat.<q>, cs.nu_hat.<q>
    filtered   cs.measured.<q>  (the control system's signal-processed measurement)
    raw        the sensor's delivered value (table RAW_SENSOR below)
    truth      truth.<q>

Thrusters: `cmd.thruster.<id>` (commanded) and `thruster.<id>.thrust` (actual, N).
Forces: `force.<term>.<axis>` with axis in x, y, z, k, m, n (N, N m).
Alarms: `cs.alarm.<name>` (nonzero while active).
A sensor's delivered value `sensor.<s>.<q>` is compared with `sensor.<s>.<q>_true` (the true
value at the sensor) or else `truth.<q>`; `sensor.<s>.valid` (0 when the sensor flags its
value invalid) and `sensor.<s>.fault` (nonzero while a fault is injected) mark the time axis.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

DOF_POSE = ("north", "east", "down", "yaw")
DOF_VELOCITY = ("u", "v", "w", "r")
FORCE_AXES = ("x", "y", "z", "k", "m", "n")

ALIASES: dict[str, tuple[str, ...]] = {"down": ("depth",), "yaw": ("heading", "psi")}

SETPOINT_PREFIXES = ("cmd.setpoint.",)
DESIRED_PREFIXES = (
    "cs.signal.desired.",
    "cs.setpoint.",
    "cs.desired.",
    "cs.reference.",
    "cs.eta_d.",
    "cs.nu_d.",
)
ESTIMATE_PREFIXES = ("cs.estimate.", "cs.eta_hat.", "cs.nu_hat.")
FILTERED_PREFIXES = ("cs.measured.",)

# The raw sensor reading of each degree of freedom, in order of preference.
RAW_SENSOR: dict[str, tuple[str, ...]] = {
    "north": ("sensor.hipap.north",),
    "east": ("sensor.hipap.east",),
    "down": ("sensor.pressure.depth", "sensor.pressure.down", "sensor.hipap.depth"),
    "yaw": ("sensor.imu.heading", "sensor.imu.yaw", "sensor.compass.heading"),
    "u": ("sensor.dvl.u", "sensor.dvl.u_b"),
    "v": ("sensor.dvl.v", "sensor.dvl.v_b"),
    "w": ("sensor.dvl.w", "sensor.dvl.w_b"),
    "r": ("sensor.imu.r",),
}

ANGLES = frozenset({"yaw", "roll", "pitch", "heading", "phi", "theta", "psi"})

_THRUSTER_CMD = re.compile(r"^cmd\.thruster\.([^.]+)$")
_THRUSTER_ACTUAL = re.compile(r"^thruster\.([^.]+)\.thrust$")
_FORCE = re.compile(r"^force\.([^.]+)\.([xyzkmn])$")
_ALARM = re.compile(r"^cs\.alarm\.([^.]+)$")
_SENSOR = re.compile(r"^sensor\.([^.]+)\.([^.]+)$")


def find(columns: Iterable[str], candidates: Sequence[str]) -> str | None:
    """The first candidate that is a column, or None."""
    present = set(columns)
    return next((c for c in candidates if c in present), None)


def roles(columns: Iterable[str], q: str) -> dict[str, str]:
    """Role name -> column for one degree of freedom; roles without a column are absent."""
    cols = list(columns)
    names = (q, *ALIASES.get(q, ()))

    def first(prefixes: Sequence[str]) -> str | None:
        return find(cols, [p + n for p in prefixes for n in names])

    found = {
        "setpoint": first(SETPOINT_PREFIXES),
        "desired": first(DESIRED_PREFIXES),
        "estimated": first(ESTIMATE_PREFIXES),
        "filtered": first(FILTERED_PREFIXES),
        "raw": find(cols, RAW_SENSOR.get(q, ())),
        "truth": first(("truth.",)),
    }
    return {role: col for role, col in found.items() if col is not None}


def thrusters(columns: Iterable[str]) -> dict[str, dict[str, str]]:
    """Thruster id -> {"commanded": column, "actual": column} (either may be missing)."""
    out: dict[str, dict[str, str]] = {}
    for c in columns:
        if m := _THRUSTER_CMD.match(c):
            out.setdefault(m.group(1), {})["commanded"] = c
        elif m := _THRUSTER_ACTUAL.match(c):
            out.setdefault(m.group(1), {})["actual"] = c
    return dict(sorted(out.items(), key=lambda kv: _natural_key(kv[0])))


def forces(columns: Iterable[str]) -> dict[str, dict[str, str]]:
    """Axis -> {term: column}, axes in the order x, y, z, k, m, n."""
    by_axis: dict[str, dict[str, str]] = {}
    for c in columns:
        if m := _FORCE.match(c):
            by_axis.setdefault(m.group(2), {})[m.group(1)] = c
    return {a: dict(sorted(by_axis[a].items())) for a in FORCE_AXES if a in by_axis}


def alarms(columns: Iterable[str]) -> dict[str, str]:
    """Alarm name -> column."""
    return {m.group(1): c for c in columns if (m := _ALARM.match(c))}


def sensor_quantities(columns: Iterable[str], sensor: str) -> dict[str, str]:
    """Delivered quantity -> its true-value column, for the quantities of one sensor that
    have one (`sensor.<s>.<q>_true`, else `truth.<q>`); status columns have none."""
    cols = set(columns)
    out: dict[str, str] = {}
    for c in sorted(cols, key=_quantity_order):
        m = _SENSOR.match(c)
        if not m or m.group(1) != sensor:
            continue
        q = m.group(2)
        if q == "valid" or q.endswith("_true"):
            continue
        true_col = f"{c}_true"
        truth = true_col if true_col in cols else _truth_for(cols, q)
        if truth is not None:
            out[c] = truth
    return out


def sensor_names(columns: Iterable[str]) -> list[str]:
    """Names of the sensors that have columns in the log."""
    return sorted({m.group(1) for c in columns if (m := _SENSOR.match(c))})


def is_angle(column: str) -> bool:
    """Whether a column holds an angle (rad in the log, degrees in plots)."""
    return quantity(column) in ANGLES


RATES = frozenset({"p", "q", "r"})
_METRES = frozenset({"north", "east", "down", "depth", "altitude", "x_ship", "y_ship"})
_SPEEDS = frozenset({"u", "v", "w", "u_b", "v_b", "w_b", "u_w", "v_w", "w_w"})


def quantity(column: str) -> str:
    return column.rsplit(".", 1)[-1].removesuffix("_true")


def is_rate(column: str) -> bool:
    """Whether a column holds an angular rate (rad/s in the log, deg/s in plots)."""
    return quantity(column) in RATES


def plot_unit(column: str) -> str:
    """The unit a plot shows a column in (angles and rates converted to degrees)."""
    q = quantity(column)
    if q in ANGLES:
        return "deg"
    if q in RATES:
        return "deg/s"
    return "m" if q in _METRES else "m/s" if q in _SPEEDS else ""


PLANT_STATES = frozenset(
    {"north", "east", "down", "yaw", "roll", "pitch", "u", "v", "w", "p", "q", "r"}
)
_PLANT_ALIASES = {"depth": "down", "heading": "yaw"}


def plant_truth(columns: Iterable[str], column: str) -> str | None:
    """The plant's own column (truth.<q>, at every log row) for a sensor quantity measured
    in the same frame (north, east, depth, heading, attitude, BODY rates); None for others
    (a DVL's velocity in its beams frame, ship-frame HiPAP coordinates)."""
    q = column.rsplit(".", 1)[-1]
    name = _PLANT_ALIASES.get(q, q)
    if name not in PLANT_STATES:
        return None
    found = f"truth.{name}"
    return found if found in set(columns) else None


def _truth_for(cols: set[str], q: str) -> str | None:
    aliases = {"depth": "down", "heading": "yaw"}
    name = "truth." + aliases.get(q, q)
    return name if name in cols else None


_QUANTITY_ORDER = ("north", "east", "down", "depth", "yaw", "heading", "u", "v", "w", "r")


def _quantity_order(column: str) -> tuple[int, str]:
    q = column.rsplit(".", 1)[-1]
    return (_QUANTITY_ORDER.index(q) if q in _QUANTITY_ORDER else len(_QUANTITY_ORDER), q)


def _natural_key(s: str) -> tuple[int, int | str]:
    return (0, int(s)) if s.isdigit() else (1, s)
