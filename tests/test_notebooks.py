"""The notebooks run, in their short form, so they cannot rot."""

import json
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
NAMES = [
    "01_reproduce_paper.ipynb",
    "02_force_model_and_k_tuning.ipynb",
    "03_replay.ipynb",
    "04_suspensions_and_faults.ipynb",
]


@pytest.mark.parametrize("name", NAMES)
def test_notebook_is_stored_without_outputs(name):
    document = json.loads((NOTEBOOKS / name).read_text())
    for cell in document["cells"]:
        if cell["cell_type"] == "code":
            assert cell["outputs"] == [] and cell["execution_count"] is None


# The paper's reproduction notebook runs every experiment (about 35 s even short):
# behind the slow marker; CI runs the other three, and tests/sim/test_reproduce.py the
# reproduction itself.
EXECUTED = [
    pytest.param(name, marks=pytest.mark.slow) if name.startswith("01_") else name for name in NAMES
]


@pytest.mark.parametrize("name", EXECUTED)
def test_notebook_executes(name, tmp_path, monkeypatch):
    monkeypatch.setenv("WBR_NOTEBOOK_SHORT", "1")
    notebook = nbformat.read(NOTEBOOKS / name, as_version=4)
    NotebookClient(
        notebook,
        timeout=600,
        kernel_name="python3",
        resources={"metadata": {"path": str(tmp_path)}},
    ).execute()
    outputs = [output for cell in notebook.cells for output in cell.get("outputs", [])]
    assert not [o for o in outputs if o.get("output_type") == "error"]
    assert any(o.get("output_type") == "display_data" for o in outputs)  # figures or the replay
