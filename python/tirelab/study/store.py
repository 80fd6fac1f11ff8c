"""The result store of a study: one record per run, keyed by its case's
hash (resolved ride and tirelab version), that survives a killed study.

    STUDY_DIR/index.sqlite   the runs: key, factor values, metrics (JSON)
    STUDY_DIR/runs/KEY.parquet   the run's channels (vehicle, front, rear)
    STUDY_DIR/study.json     the study: its file, factors, design, cases' keys
    STUDY_DIR/table.csv      its table as the last run left it

A run's channels are written to a temporary file and renamed into place,
then its row is committed: a run is in the store only when both are, so a
kill at any point leaves the store as it was or with the run complete.
"""

from __future__ import annotations

import json
import os
import sqlite3
from contextlib import contextmanager
from pathlib import Path

import pandas as pd


class Store:
    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self._connection = None
        (self.folder / "runs").mkdir(parents=True, exist_ok=True)
        for stale in [*(self.folder / "runs").glob(".*.tmp"), *self.folder.glob(".*.tmp")]:
            if not _alive(stale):  # a write killed before its rename (not one another process is making)
                stale.unlink(missing_ok=True)
        with self._db() as db:
            db.execute("CREATE TABLE IF NOT EXISTS runs (key TEXT PRIMARY KEY, study TEXT, tirelab TEXT, "
                       "values_json TEXT, metrics_json TEXT)")

    @contextmanager
    def _db(self):
        """The store's connection, committed on success (rolled back on failure)."""
        if self._connection is None:
            self._connection = sqlite3.connect(self.folder / "index.sqlite", timeout=30)
            # write-ahead log, synced at checkpoints: a commit is not lost when the process is killed (only
            # the last ones, were the machine itself to fail), and costs no fsync (11 ms each here otherwise)
            self._connection.execute("PRAGMA journal_mode=WAL")
            self._connection.execute("PRAGMA synchronous=NORMAL")
        with self._connection as db:
            yield db

    def close(self) -> None:
        if self._connection is not None:
            self._connection.close()
            self._connection = None

    @staticmethod
    def exists(folder: str | Path) -> bool:
        return (Path(folder) / "index.sqlite").is_file()

    def channels_path(self, key: str) -> Path:
        return self.folder / "runs" / f"{key}.parquet"

    def done(self) -> set[str]:
        """The keys of the runs stored whole."""
        with self._db() as db:
            keys = {k for (k,) in db.execute("SELECT key FROM runs")}
        return {k for k in keys if self.channels_path(k).is_file()}

    def put(self, key: str, study: str, version: str, values: dict, metrics: dict, channels: pd.DataFrame) -> None:
        path = self.channels_path(key)
        tmp = path.with_name(f".{key}.{os.getpid()}.tmp")
        channels.to_parquet(tmp)
        os.replace(tmp, path)
        with self._db() as db:
            db.execute("INSERT OR REPLACE INTO runs VALUES (?, ?, ?, ?, ?)",
                       (key, study, version, json.dumps(values), json.dumps(metrics)))

    def write_json(self, name: str, data) -> None:
        """A file of the folder (the study's description), whole or not at all."""
        tmp = self.folder / f".{name}.{os.getpid()}.tmp"
        tmp.write_text(json.dumps(data, indent=1, default=str))
        os.replace(tmp, self.folder / name)

    def write_table(self, table: pd.DataFrame) -> None:
        """The study's table, `table.csv`, whole or not at all."""
        tmp = self.folder / f".table.csv.{os.getpid()}.tmp"
        table.to_csv(tmp, index=False)
        os.replace(tmp, self.folder / "table.csv")

    def rows(self, keys: list[str] | None = None) -> pd.DataFrame:
        """One row per stored run: its key, factor values and metrics."""
        with self._db() as db:
            got = list(db.execute("SELECT key, values_json, metrics_json FROM runs"))
        rows = {k: {"key": k, **json.loads(v), **json.loads(m)} for k, v, m in got}
        order = keys if keys is not None else sorted(rows)
        return pd.DataFrame([rows[k] for k in order if k in rows])

    def values(self) -> dict[str, dict]:
        """Each stored run's factor values and resolved ride, by key."""
        with self._db() as db:
            return {k: json.loads(v) for k, v in db.execute("SELECT key, values_json FROM runs")}

    def channels(self, key: str) -> pd.DataFrame:
        return pd.read_parquet(self.channels_path(key))


def _alive(tmp: Path) -> bool:
    """Whether the process that writes `tmp` (`.NAME.PID.tmp`) still runs."""
    try:
        pid = int(tmp.name.rsplit(".", 2)[-2])
    except (ValueError, IndexError):
        return False
    if pid == os.getpid():
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True
