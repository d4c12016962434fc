"""Files written as one set, the way the library's AtomicFileSet writes them (pure Python).

Every file goes to a temporary name beside its target first and is renamed onto it only
when all of them were written, so an error (or an interrupt) leaves no partial output and
no file of the set half-updated. meshcolors.usd writes a layer and its textures this way,
meshcolors.batch its results table.
"""

from __future__ import annotations

import os
import secrets
from typing import Callable, List, Sequence, Tuple


def write_set(targets: Sequence[Tuple[str, Callable[[str], None]]]) -> List[str]:
    """Writes each (target path, writer(temporary path)) of `targets` as one set: a writer
    writes its file at the temporary path it is given (same directory and extension as the
    target, created empty with the permissions a plain open gives), and the temporaries are
    renamed onto their targets once every writer returned. Raises what a writer raised, with
    every temporary removed. Returns the target paths."""
    temporaries: List[Tuple[str, str]] = []
    try:
        for target, write in targets:
            directory = os.path.dirname(os.path.abspath(target))
            base, ext = os.path.splitext(os.path.basename(target))
            # The extension kept for writers that choose the format by it.
            tmp = os.path.join(directory, f".{base}.{secrets.token_hex(6)}{ext}")
            os.close(os.open(tmp, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o666))
            temporaries.append((tmp, target))
            write(tmp)
        for tmp, target in temporaries:
            os.replace(tmp, target)
        temporaries = []
    finally:
        for tmp, _ in temporaries:
            if os.path.exists(tmp):
                os.unlink(tmp)
    return [target for target, _ in targets]
