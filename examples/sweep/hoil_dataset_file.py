"""Opening hoil's dataset files (Minari's HDF5 layout) for the scripts of examples/sweep, with the
messages they stop on: a missing file, a file that is not HDF5, a file without episodes, a hoil
file whose seal does not match (cut short, or a byte changed)."""
import re
import struct
import zlib
from pathlib import Path

# hoil's seal (include/hoil/data/seal.hpp), at the start of the HDF5 user block, little-endian:
# "HOILDATA" | u32 seal version | u64 file length | u32 CRC-32 of every other byte of the file.
SEAL_MAGIC = b"HOILDATA"
SEAL_CRC_OFFSET = 20


class InputError(Exception):
    """Bad input to a script: the message names the file or the option and what is wrong."""


def verify_seal(path):
    """Refuses a file that carries hoil's seal but does not match it, as hoil's own reader does.
    A file without the seal (a Minari dataset, say) is left to HDF5."""
    with open(path, "rb") as f:
        header = f.read(SEAL_CRC_OFFSET + 4)
        if not header.startswith(SEAL_MAGIC):
            return
        if len(header) < SEAL_CRC_OFFSET + 4:
            raise InputError(f"{path}: truncated: shorter than hoil's seal")
        length, crc = struct.unpack_from("<Q", header, 12)[0], struct.unpack_from("<I", header, SEAL_CRC_OFFSET)[0]
        actual = zlib.crc32(header[:SEAL_CRC_OFFSET])
        size = SEAL_CRC_OFFSET + 4
        while chunk := f.read(1 << 20):
            actual = zlib.crc32(chunk, actual)
            size += len(chunk)
    if size != length:
        raise InputError(f"{path}: truncated or extended: {size} bytes, hoil's seal says {length}")
    if actual != crc:
        raise InputError(f"{path}: checksum mismatch: the file was changed after hoil wrote it")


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
    verify_seal(path)
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"{path}: not an HDF5 file ({e})") from None
    numbered = sorted((int(m.group(1)), k) for k in f.keys() if (m := re.fullmatch(r"episode_(\d+)", k)))
    if not numbered:
        f.close()
        raise InputError(f"{path}: no episode_<i> groups (not a hoil or Minari dataset)")
    return f, numbered
