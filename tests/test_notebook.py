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


def test_training_notebook_executes_on_a_tiny_budget(tmp_path, monkeypatch):
    monkeypatch.setenv("ARTIC_NB_TIMESTEPS", "2000")
    nb = nbformat.read(NB.parent / "train_evaluate.ipynb", as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))
    assert "success" in text and "driver" in text and "ebs" in text
    assert not any(o.get("output_type") == "error" for c in nb.cells for o in c.get("outputs", []))


def test_spatial_seed000_notebook_executes(tmp_path):
    nb = nbformat.read(NB.parent / "spatial_seed000.ipynb", as_version=4)
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells for o in c.get("outputs", []))
    assert "brakes on tractor: max articulation" in text and "jack-knife True" in text
    assert "trailer brakes off" in text and "steady turn" in text
    assert not any(o.get("output_type") == "error" for c in nb.cells for o in c.get("outputs", []))
