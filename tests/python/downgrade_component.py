"""Makes a store look as an older freehoi wrote it: in every shard, the component group's
schema_version attribute is set to VERSION and the named fields' datasets are deleted (the
fields that version did not have). h5py alone, no freehoi code.

Usage: downgrade_component.py STORE COMPONENT VERSION FIELD [FIELD ...]
"""
import glob
import os
import sys

import h5py


def main(argv):
    store, component, version, fields = argv[0], argv[1], int(argv[2]), argv[3:]
    shards = sorted(glob.glob(os.path.join(store, "shard-*.h5")))
    if not shards:
        raise SystemExit(f"{store}: no shards")
    for path in shards:
        with h5py.File(path, "r+") as f:
            group = f.get(f"components/{component}")
            if group is None:
                continue
            group.attrs["schema_version"] = version
            for name in fields:
                if name not in group:
                    raise SystemExit(f"{path}: {component} has no field {name}")
                del group[name]
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
