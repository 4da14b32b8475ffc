"""The REP-2011 type hashes of the px4_msgs messages an agent speaks with PX4, computed by rosbags
(which shares no code with gvdeploy) from the vendored .msg files of PX4 1.16 and 1.17: both
releases give the hashes recorded in px4_msgs/hashes.json, which the library's own computation is
checked against (gvdeploy_ros2::type_hash's tests)."""

import json
from pathlib import Path

from rosbags.typesys import Stores, get_typestore, get_types_from_msg

HERE = Path(__file__).resolve().parents[2] / "px4_msgs"


def test_both_releases_hash_as_recorded():
    recorded = json.loads((HERE / "hashes.json").read_text())
    for release in ["1.16", "1.17"]:
        store = get_typestore(Stores.EMPTY)
        types = {}
        for path in sorted((HERE / release).glob("*.msg")):
            types.update(get_types_from_msg(path.read_text(), f"px4_msgs/msg/{path.stem}"))
        store.register(types)
        got = {name: store.hash_rihs01(name) for name in types}
        assert got == recorded, release
