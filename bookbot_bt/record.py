"""Run recordings (docs/recordings.md): kept for imports; the code is `bookbot_bt.recording`.

Line 1 of a JSON-lines recording is the header (tree, its file's hash, parameters, seed,
package versions, every node with its kind and settings); then one ``tick`` line per tick
(statuses that changed in the order they changed, the nodes visited, feedback, blackboard
writes, clock time); a ``halt`` line when the tree was stopped from outside; last an ``end``
line with the result. An MCAP recording carries the same records on its /tree channels.
"""

from __future__ import annotations

from bookbot_bt.recording import (
    FORMAT,
    MAX_ARRAY_ELEMENTS,
    VERSION,
    Recording,
    RecordingError,
    package_versions,
    read_recording,
    to_json,
)
from bookbot_bt.recording.jsonl import JsonlWriter as Recorder

__all__ = [
    "FORMAT",
    "MAX_ARRAY_ELEMENTS",
    "VERSION",
    "Recorder",
    "Recording",
    "RecordingError",
    "package_versions",
    "read_recording",
    "to_json",
]
