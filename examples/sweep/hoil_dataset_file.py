"""Opening hoil's dataset files (Minari's HDF5 layout) for the scripts of examples/sweep, with the
messages they stop on: a missing file, a file that is not HDF5, a file without episodes."""
import re
from pathlib import Path


class InputError(Exception):
    """Bad input to a script: the message names the file or the option and what is wrong."""


def open_episodes(path):
    """(the open h5py.File, its episodes as (i, group name) pairs in the order of i) for the dataset
    file at path, whose episodes are the groups /episode_<i>. Use the file in a with block."""
    try:
        import h5py
    except ImportError:
        raise InputError("python3-h5py is not installed (scripts/install-deps.sh installs it)") from None
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"{path}: not an HDF5 file ({e})") from None
    numbered = sorted((int(m.group(1)), k) for k in f.keys() if (m := re.fullmatch(r"episode_(\d+)", k)))
    if not numbered:
        f.close()
        raise InputError(f"{path}: no episode_<i> groups (not a hoil or Minari dataset)")
    return f, numbered
