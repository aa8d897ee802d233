"""All of a job's files or none: they are written into a temporary folder beside the target
and moved into it only when every one exists.

    with staged_output(out_dir) as staging:
        write(os.path.join(staging, "report.json")) ...
    # here out_dir holds the new files; after an exception it is as it was

The staging folder is a hidden sibling of the target (same file system, so the moves are
renames). On success: a target that did not exist is the staging folder renamed; into an
existing one each file is moved with os.replace, which replaces a file of the same name in
one step and leaves the target's other files alone. On an exception the staging folder is
removed and the exception goes on.
"""

import contextlib
import os
import shutil
import tempfile


@contextlib.contextmanager
def staged_output(target):
    """Yield a new empty folder beside `target`; move its files into `target` (made if
    missing) when the block ends without an exception, else remove it."""
    target = os.path.abspath(os.fspath(target))
    parent = os.path.dirname(target)
    os.makedirs(parent, exist_ok=True)
    if os.path.exists(target) and not os.path.isdir(target):
        raise NotADirectoryError(f"{target} exists and is not a folder")
    staging = tempfile.mkdtemp(prefix=f".{os.path.basename(target)}.", suffix=".partial",
                               dir=parent)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(staging, 0o777 & ~umask)  # as a folder made by os.makedirs (mkdtemp: 0o700)
    try:
        yield staging
        if not os.path.isdir(target):
            os.rename(staging, target)
            return
        for name in sorted(os.listdir(staging)):
            os.replace(os.path.join(staging, name), os.path.join(target, name))
    finally:
        shutil.rmtree(staging, ignore_errors=True)
