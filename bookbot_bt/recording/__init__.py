"""Run recordings in two formats (docs/recordings.md) and the Foxglove live view.

```python
from bookbot_bt.recording import read_recording
recording = read_recording("run.jsonl")     # or run.mcap; RecordingError if it is not one
recording.statuses_at(12)                   # {node id: status} after tick 12
```
"""

from __future__ import annotations

from pathlib import Path

from bookbot_bt.recording.model import Recording
from bookbot_bt.recording.outputs import (
    check_record_target,
    default_output,
    record_format,
    safe_stem,
)
from bookbot_bt.recording.values import (
    FORMAT,
    MAX_ARRAY_ELEMENTS,
    VERSION,
    RecordingError,
    package_versions,
    to_json,
)

__all__ = [
    "FORMAT",
    "MAX_ARRAY_ELEMENTS",
    "VERSION",
    "Recording",
    "RecordingError",
    "check_record_target",
    "default_output",
    "package_versions",
    "read_recording",
    "record_format",
    "safe_stem",
    "to_json",
]

#: Larger files are refused before reading (a recording of a long run is some MB).
MAX_FILE_B = 2 * 1024**3


def read_recording(path: str | Path) -> Recording:
    """Read and check a recording of either format (told apart by its first bytes).

    Raises:
        RecordingError: naming the file and line (or message) and the field at fault.
    """
    from bookbot_bt.recording.jsonl import read_jsonl
    from bookbot_bt.recording.mcap_file import is_mcap, read_mcap

    file = Path(path)
    try:
        if file.stat().st_size > MAX_FILE_B:
            raise RecordingError(f"{file}: larger than {MAX_FILE_B >> 30} GiB")
        data = file.read_bytes()
    except OSError as error:
        raise RecordingError(f"{file}: cannot read: {error.strerror}") from error
    if is_mcap(data):
        return read_mcap(file, data)
    return read_jsonl(file, data)
