"""Files made to harm, for the tests that show a run folder is read as data: a pickle that runs a
command when it is loaded, behind the header the pickle checkpoints of versions before 0.2 had."""

from __future__ import annotations

import hashlib
import pickle
from pathlib import Path

# the header of the pickle checkpoints before 0.2: magic, payload length, payload sha256
OLD_PICKLE_MAGIC = b"hexapod_ga pickle 1\n"


class _Touch:
    """Unpickled, it runs ``touch MARKER`` through ``os.system``."""

    def __init__(self, marker: Path) -> None:
        self.marker = marker

    def __reduce__(self):
        import os

        return (os.system, (f"touch {self.marker}",))


def harmful_pickle(marker: Path) -> bytes:
    """A pickle that, loaded, creates ``marker``; behind a header whose sha256 checks out."""
    payload = pickle.dumps(
        {"config": {}, "state": _Touch(marker)}, protocol=pickle.HIGHEST_PROTOCOL
    )
    digest = hashlib.sha256(payload).digest()
    return OLD_PICKLE_MAGIC + len(payload).to_bytes(8, "little") + digest + payload
