"""Each log format's records, by source: ``read_records(path, mapping)``.

A reader returns, per source the mapping reads (a bag's topic; "" for the one stream of
an mpacklog file or a table), a :class:`Stream`: the records' stamps [s] and their
fields by path, in the order the log holds them (:mod:`.stamps` puts them in order):

- ``ros2``: a rosbag2 (a folder with its ``metadata.yaml``, SQLite3 or MCAP storage)
  through ``rosbags``, which deserializes each message with the ROS 2 types it knows and
  DIABLO's (:mod:`.ros2_messages`); the stamp is each message's ``header.stamp``, or the
  bag's receive time (``time = "received"``);
- ``mpacklog``: one dictionary per record (Upkie's spines) through ``mpacklog``;
- ``table``: a CSV file (a header row, then one row per record) or a Parquet file
  through ``pyarrow``; a column's name is the field's path, whole
  (``imu.orientation[0]`` names a column).
"""

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from wbr_dyn.exceptions import RunLogError

from .log_mapping import LogMapping
from .record_fields import field_value, parse_path
from .ros2_messages import DIABLO_TYPES


@dataclass(frozen=True)
class Stream:
    """One source's records: their stamps [s] and a field's values by its path.

    The stamps are from ``origin`` [s] (a clock's, such as since 1970): a bag's
    nanoseconds since 1970 do not fit a float's 16 digits, their difference to the
    bag's first stamp does.
    """

    stamps: np.ndarray
    field: Callable[[str], np.ndarray]  # a path -> one value per record (NaN: missing)
    origin: float = 0.0


Records = dict[str, Stream]


def _records_stream(stamps: list[float], records: list[object], origin: float = 0.0) -> Stream:
    def field(path: str) -> np.ndarray:
        parts = parse_path(path)
        return np.array([field_value(record, parts) for record in records], dtype=float)

    return Stream(np.array(stamps, dtype=float), field, origin)


def read_records(path: Path, mapping: LogMapping) -> Records:
    """The records of the sources ``mapping`` reads, from the log at ``path``."""
    if not path.exists():
        raise RunLogError(f"log not found: {path}")
    reader = {"ros2": _ros2, "mpacklog": _mpacklog, "table": _table}[mapping.format]
    return reader(path, mapping)


def ros2_typestore() -> object:
    """ROS 2 Humble's message types and DIABLO's, for reading and writing bags."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types: dict = {}
    for name, text in DIABLO_TYPES.items():
        types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


def _topic(name: str) -> str:
    return "/" + name.lstrip("/")


def _ros2(path: Path, mapping: LogMapping) -> Records:
    from rosbags.highlevel import AnyReader
    from rosbags.interfaces import Connection

    sources = {mapping.imu_source, mapping.joints_source}
    found: dict[str, tuple[list[float], list[object]]] = {source: ([], []) for source in sources}
    by_topic = {_topic(source): source for source in sources}
    try:
        with AnyReader([path], default_typestore=ros2_typestore()) as reader:  # type: ignore[arg-type]
            connections: list[Connection] = [
                c for c in reader.connections if _topic(c.topic) in by_topic
            ]
            present = {_topic(c.topic) for c in connections}
            missing = sorted(set(by_topic) - present)
            if missing:
                topics = sorted({c.topic for c in reader.connections})
                raise RunLogError(
                    f"{path} has no topic {', '.join(missing)}; it has {', '.join(topics)}"
                )
            origin: int | None = None  # [ns] the first stamp read
            for connection, received, raw in reader.messages(connections=connections):
                message = reader.deserialize(raw, connection.msgtype)
                stamps, records = found[by_topic[_topic(connection.topic)]]
                records.append(message)
                if mapping.time == "received":
                    nanoseconds = int(received)
                elif mapping.time == "header.stamp":
                    stamp = message.header.stamp
                    nanoseconds = int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)
                else:
                    value = field_value(message, parse_path(mapping.time))
                    if not math.isfinite(value):  # kept, for clean_stamps to refuse
                        stamps.append(math.nan)
                        continue
                    nanoseconds = round(value * 1e9)
                origin = nanoseconds if origin is None else origin
                stamps.append((nanoseconds - origin) * 1e-9)
    except RunLogError:
        raise
    except Exception as exc:  # rosbags' own errors: a damaged or foreign bag
        raise RunLogError(f"cannot read the ROS 2 bag {path}: {exc}") from None
    start = 0.0 if origin is None else origin * 1e-9
    return {source: _records_stream(*found[source], start) for source in sources}


def _mpacklog(path: Path, mapping: LogMapping) -> Records:
    import msgpack

    time = parse_path(mapping.time)
    stamps: list[float] = []
    records: list[object] = []
    try:
        with path.open("rb") as stream:
            for record in msgpack.Unpacker(stream, raw=False, strict_map_key=False):
                stamps.append(field_value(record, time))
                records.append(record)
    except (OSError, ValueError, msgpack.ExtraData, msgpack.FormatError) as exc:
        raise RunLogError(f"cannot read the mpacklog {path}: {exc}") from None
    return {"": _records_stream(stamps, records)}


def _table(path: Path, mapping: LogMapping) -> Records:
    import pyarrow as pa
    import pyarrow.csv
    import pyarrow.parquet

    try:
        if path.suffix == ".parquet":
            table = pyarrow.parquet.read_table(path)
        elif path.suffix == ".csv":
            table = pyarrow.csv.read_csv(path)
        else:
            raise RunLogError(f"a table log is a .csv or .parquet file, got {path}")
    except RunLogError:
        raise
    except (OSError, pa.ArrowException) as exc:
        raise RunLogError(f"cannot read the table {path}: {exc}") from None
    columns = set(table.column_names)

    def field(name: str) -> np.ndarray:
        if name not in columns:
            raise RunLogError(
                f"{path} has no column {name!r}; it has {', '.join(table.column_names)}"
            )
        return np.asarray(table.column(name).to_numpy(zero_copy_only=False), dtype=float)

    return {"": Stream(field(mapping.time), field)}
