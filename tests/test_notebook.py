"""The validation notebook executes top to bottom (seed 001 roundabout, seed 000 brake on a bend)."""
from pathlib import Path

import nbformat
from nbclient import NotebookClient

NB = Path(__file__).resolve().parent.parent / "notebooks" / "validation.ipynb"


def test_validation_notebook_executes(tmp_path):
    nb = nbformat.read(NB, as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))
    assert "unsteered" in text and "path-following" in text
    assert "jack-knife True" in text and "jack-knife False" in text
    assert not any(o.get("output_type") == "error" for c in nb.cells for o in c.get("outputs", []))
