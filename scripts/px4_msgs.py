#!/usr/bin/env python3
"""Writes crates/gvdeploy-ros2/src/px4_msgs.rs, the serde structs of the px4_msgs messages an agent
flying PX4 speaks, from the .msg files vendored in crates/gvdeploy-ros2/px4_msgs/1.16 (PX4's
px4_msgs, BSD-3-Clause; 1.17's define the same fields: only constants and comments differ).
Field by field in the file's order, each field's comment kept. Run it again after updating the
vendored files; the Rust tests check the structs against the files' definitions."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "crates/gvdeploy-ros2/px4_msgs/1.16"
OUT = ROOT / "crates/gvdeploy-ros2/src/px4_msgs.rs"
MESSAGES = ["VehicleLocalPosition", "VehicleStatus", "OffboardControlMode", "TrajectorySetpoint",
            "VehicleCommand"]
RUST = {"bool": "bool", "uint8": "u8", "uint16": "u16", "uint32": "u32", "uint64": "u64",
        "int8": "i8", "int16": "i16", "int32": "i32", "int64": "i64", "float32": "f32",
        "float64": "f64"}


def fields(text):
    """(type, array length or None, name, comment) of every field, constants skipped."""
    out = []
    for line in text.splitlines():
        body, _, comment = line.partition("#")
        parts = body.split()
        if len(parts) < 2 or "=" in body:
            continue
        ty, name = parts[0], parts[1]
        n = None
        if ty.endswith("]"):
            ty, _, n = ty[:-1].partition("[")
            n = int(n)
        out.append((ty, n, name, comment.strip()))
    return out


def struct(name, text):
    first = next((l.lstrip("# ").strip() for l in text.splitlines() if l.startswith("#")), name)
    lines = [f"/// `px4_msgs/msg/{name}`: {first}",
             "#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]",
             f"pub struct {name} {{"]
    for ty, n, field, comment in fields(text):
        rust = RUST[ty] if n is None else f"[{RUST[ty]}; {n}]"
        doc = comment.replace("[", "\\[").replace("]", "\\]") or field
        lines.append(f"    /// {doc}")
        ident = f"r#{field}" if field in {"type", "yield"} else field
        lines.append(f"    pub {ident}: {rust},")
    lines.append("}")
    return "\n".join(lines)


def main():
    parts = ["//! The px4_msgs messages an agent flying PX4 speaks (PX4 1.16–1.17), field by field as",
             "//! their .msg files declare them (`crates/gvdeploy-ros2/px4_msgs/`). Written by",
             "//! `scripts/px4_msgs.py` from those files: do not edit by hand.",
             "",
             "use serde::{Deserialize, Serialize};",
             ""]
    for m in MESSAGES:
        parts.append(struct(m, (SRC / f"{m}.msg").read_text()))
        parts.append("")
    parts.append("crate::msgs::ros_message! {")
    for m in MESSAGES:
        parts.append(f'    {m} => "px4_msgs/msg/{m}",')
    parts.append("}")
    OUT.write_text("\n".join(parts) + "\n")


if __name__ == "__main__":
    main()
