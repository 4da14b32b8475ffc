"""Issue 36: `sweep.parquet` read by pyarrow, polars and DuckDB (none shares code with the
Parquet writer gvdeploy links) holds the rows of `sweep.csv`, read by Python's csv module, with
their types: `seed` an unsigned integer, the counts integers, the figures doubles, an empty cell
or a refused run's NaN null. The sweep has safe, unsafe and refused runs and drawn values."""

import csv
import math
import os
import pathlib
import subprocess

import duckdb
import polars
import pyarrow
import pyarrow.parquet

BIN = pathlib.Path(os.environ.get("GVDEPLOY_BIN_DIR", "target/debug")) / "gvdeploy"
# tests/data's small sweep (safe and unsafe runs), its workspace jittered enough that some runs
# find no feasible start (refused)
SCENARIO = (pathlib.Path(__file__).parents[1] / "data" / "sweep_beyond.toml").read_text().replace(
    "workspace_jitter = 0.2", "workspace_jitter = 4.9")
INTEGERS = {"seed", "fallback_steps", "clamped_steps"}
TEXT = {"status", "draws", "reason"}


def expected(path):
    """The CSV's rows as Python values: '' (and a refused run's NaN) as None."""
    rows = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            out = {}
            for k, v in row.items():
                if v == "" or v == "NaN":
                    out[k] = None
                elif k in INTEGERS:
                    out[k] = int(v)
                elif k in TEXT:
                    out[k] = v
                else:
                    out[k] = float(v)
            rows.append(out)
    return rows


def sweep(tmp_path):
    file = tmp_path / "sweep.toml"
    file.write_text(SCENARIO)
    out = tmp_path / "out"
    run = subprocess.run([str(BIN), "sweep", str(file), "--runs", "40", "--out", str(out), "--quiet"],
                         capture_output=True, text=True)
    assert run.returncode == 3, run.stderr
    return out


def test_every_reader_sees_the_csvs_rows_with_their_types(tmp_path):
    out = sweep(tmp_path)
    rows = expected(out / "sweep.csv")
    statuses = {r["status"] for r in rows}
    assert statuses == {"safe", "unsafe", "refused"}, statuses
    columns = list(rows[0].keys())

    table = pyarrow.parquet.read_table(out / "sweep.parquet")
    assert table.column_names == columns
    assert table.schema.field("seed").type == pyarrow.uint64()
    assert table.schema.field("fallback_steps").type == pyarrow.int64()
    assert table.schema.field("min_cell_margin").type == pyarrow.float64()
    assert table.schema.field("reason").type == pyarrow.string()
    assert table.to_pylist() == rows

    frame = polars.read_parquet(out / "sweep.parquet")
    assert frame.schema["seed"] == polars.UInt64
    assert frame.to_dicts() == rows

    got = duckdb.sql(f"SELECT * FROM read_parquet('{out / 'sweep.parquet'}') ORDER BY seed")
    assert [d[0] for d in got.description] == columns
    assert [dict(zip(columns, r)) for r in got.fetchall()] == rows
    # a refused run has no margin, and says why
    refused = [r for r in rows if r["status"] == "refused"]
    assert all(r["min_cell_margin"] is None and r["reason"] for r in refused)
    assert all(not math.isnan(r["min_cell_margin"]) for r in rows if r["min_cell_margin"] is not None)
