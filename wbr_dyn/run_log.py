"""A recorded run: time series and metadata, shared by ``sim`` and ``analysis``.

Saved as one ``.npz`` file (numpy's open zip-of-arrays format): one array per
channel, ``time`` first, plus ``__metadata__``, a JSON document holding the
schema version, the status, every parameter of the run, the seed, package
versions and the git revision. Writing is atomic (a temporary file in the
same folder, then a rename), so an interrupted save leaves no partial log.
Loading checks the schema and the shapes; a corrupt or foreign file gives a
:class:`~wbr_dyn.exceptions.RunLogError`.
"""

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .atomic_file import atomic_file
from .exceptions import RunLogError

SCHEMA = "wbr-dyn/run-log"
SCHEMA_VERSION = 1
# completed: ran its whole duration (and, if it drove, crossed its terrain);
# stopped-short: it drove, was still moving, but never got past the terrain's end
# in its time; stalled: it drove and its wheels stopped short of the end (terrain
# they cannot climb); fell, diverged: ended early; interrupted: stopped by the user
# (Ctrl-C); measured: a real robot's log, imported (its sensors, no simulator truth).
STATUSES = (
    "completed", "stopped-short", "stalled", "fell", "diverged", "interrupted", "measured",
)  # fmt: skip
_METADATA_KEY = "__metadata__"
ENGINE_NAMES = {"pybullet": "PyBullet", "mujoco": "MuJoCo"}  # the log's name -> the written one


@dataclass
class RunLog:
    """Channels (arrays whose first axis is time) and metadata of one run."""

    channels: dict[str, np.ndarray]
    metadata: dict[str, object] = field(default_factory=dict)
    status: str = "completed"

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise RunLogError(f"run status must be one of {STATUSES}, got {self.status!r}")
        if "time" not in self.channels:
            raise RunLogError("a run log needs a 'time' channel")
        length = len(self.channels["time"])
        for name, values in self.channels.items():
            if len(values) != length:
                raise RunLogError(
                    f"channel {name!r} has {len(values)} samples, 'time' has {length}"
                )

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.channels[name]
        except KeyError:
            raise RunLogError(
                f"run log has no channel {name!r}; it has {sorted(self.channels)}"
            ) from None

    @property
    def time(self) -> np.ndarray:
        """The samples' times [s]."""
        return self.channels["time"]

    @property
    def engine(self) -> str:
        """The physics engine's name as people write it ("PyBullet", "MuJoCo").

        From the metadata; "simulator" when the log does not say.
        """
        simulator = self.metadata.get("simulator")
        name = simulator.get("engine", "") if isinstance(simulator, dict) else ""
        return ENGINE_NAMES.get(name, "simulator")

    def __len__(self) -> int:
        return len(self.time)

    def save(self, path: Path | str) -> Path:
        """Write atomically to ``path`` (.npz), uncompressed.

        Zlib saves only about a quarter of a run's bytes for many times the writing time, which a
        study pays on every run (``benchmarks/bench_study.py`` measures it).
        """
        path = Path(path)
        if path.suffix != ".npz":
            raise RunLogError(f"run logs are .npz files, got {path}")
        path.parent.mkdir(parents=True, exist_ok=True)
        document = {
            "schema": SCHEMA,
            "schema_version": SCHEMA_VERSION,
            "status": self.status,
            "metadata": self.metadata,
        }
        arrays = {name: np.asarray(values) for name, values in self.channels.items()}
        arrays[_METADATA_KEY] = np.array(json.dumps(document, default=str))
        with atomic_file(path, binary=True) as stream:
            np.savez(stream, **arrays)  # type: ignore[arg-type]  # numpy's stub: allow_pickle
        return path

    @classmethod
    def load(cls, path: Path | str) -> "RunLog":
        """Read a log written by :meth:`save`."""
        path = Path(path)
        if not path.is_file():
            raise RunLogError(f"run log not found: {path}")
        try:
            with np.load(path, allow_pickle=False) as archive:
                if _METADATA_KEY not in archive.files:
                    raise RunLogError(f"{path} is not a wbr-dyn run log (no metadata)")
                document = json.loads(str(archive[_METADATA_KEY]))
                channels = {name: archive[name] for name in archive.files if name != _METADATA_KEY}
        except RunLogError:
            raise
        except (OSError, ValueError, zipfile.BadZipFile, EOFError, json.JSONDecodeError) as exc:
            raise RunLogError(
                f"cannot read run log {path}: corrupt or not an .npz file ({exc})"
            ) from None
        if not isinstance(document, dict) or document.get("schema") != SCHEMA:
            raise RunLogError(
                f"{path} is not a wbr-dyn run log (schema {document.get('schema')!r})"
            )
        version = document.get("schema_version")
        if version != SCHEMA_VERSION:
            raise RunLogError(
                f"run log {path} has schema version {version!r}; "
                f"this wbr-dyn reads {SCHEMA_VERSION}"
            )
        try:
            return cls(channels, document.get("metadata", {}), document.get("status", ""))
        except RunLogError as exc:
            raise RunLogError(f"run log {path}: {exc}") from None


def log_file_name(key: str) -> str:
    """A run key (``terrain/controller[/variant]``) as a log's file name.

    ``/`` as ``__``, no ``=``, ``.npz``.
    """
    return key.replace("/", "__").replace("=", "") + ".npz"
