"""Running the teaching notebooks (``notebooks/``): the one runner of the tests and of ``tools/render_notebooks.py``.

A notebook runs top to bottom in a fresh ``python3`` Jupyter kernel, from its own folder, with the folder holding
this ``derivations`` package first on the kernel's ``PYTHONPATH`` (so the notebooks import the very package that
runs them, a checkout's included) and figures drawn without a display (``MPLBACKEND=Agg``).  nbclient and nbformat
(the ``notebooks`` extra) are imported only when a notebook is run, never with this module.

>>> kernel_env({"PYTHONPATH": "elsewhere"})["PYTHONPATH"].split(os.pathsep) == [str(PACKAGE_PARENT), "elsewhere"]
True
"""

from __future__ import annotations

import asyncio
import os
import tempfile
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

__all__ = ["PACKAGE_PARENT", "kernel_env", "execute_notebook"]

#: The folder that holds the ``derivations`` package (the repository root of a checkout).
PACKAGE_PARENT = Path(__file__).resolve().parents[2]


def kernel_env(base: Mapping[str, str] | None = None) -> dict[str, str]:
    """The environment of a notebook's kernel: ``base`` (default ``os.environ``) with :data:`PACKAGE_PARENT` first on
    ``PYTHONPATH`` and ``MPLBACKEND=Agg``."""
    env = dict(os.environ if base is None else base)
    env["PYTHONPATH"] = os.pathsep.join([str(PACKAGE_PARENT)] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    env["MPLBACKEND"] = "Agg"
    return env


def execute_notebook(
    path: str | Path,
    *,
    timeout: int = 120,
    replace: Mapping[str, str] | None = None,
    append: Iterable[str] = (),
) -> Any:
    """Execute one notebook in a fresh ``python3`` kernel from its folder; return the executed notebook node.

    ``timeout`` is per cell, in seconds.  ``replace`` maps a cell tag to new source for the cells so tagged (another
    input for an exercise); ``append`` are code cells run after the notebook's own.  The notebook file is not
    modified.  Raises nbclient's ``CellExecutionError`` (naming the cell and the error) if a cell fails.
    """
    import nbformat
    from nbclient import NotebookClient

    path = Path(path)
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        for tag, source in (replace or {}).items():
            if tag in cell.metadata.get("tags", []):
                cell.source = source
    for source in append:
        nb.cells.append(nbformat.v4.new_code_cell(source))
    from jupyter_client.manager import AsyncKernelManager

    # over IPC (a socket file in a private folder), not TCP: nothing else on the machine can talk to the kernel,
    # and ipykernel has no reason to warn that its traffic is unencrypted
    with tempfile.TemporaryDirectory() as sockets:
        km = AsyncKernelManager(kernel_name="python3", transport="ipc", ip=str(Path(sockets) / "kernel"))
        client = NotebookClient(
            nb,
            km=km,
            timeout=timeout,
            kernel_name="python3",
            allow_errors=False,
            resources={"metadata": {"path": str(path.resolve().parent)}},
        )

        async def run() -> None:
            try:
                await client.async_execute(env=kernel_env())
            finally:  # the kernel manager is ours, so is its shutdown (nbclient stops only kernels it started)
                if km.has_kernel:
                    await km.shutdown_kernel(now=True)

        # in an event loop of its own, closed afterwards: nbclient's synchronous execute() leaves a new loop open in
        # each thread that calls it (a ResourceWarning, with its socket pair, whenever the thread's loop is collected)
        asyncio.run(run())
    return nb
