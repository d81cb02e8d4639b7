"""The Python code of README.md and doc/tutorial.md runs as written: every ```python block that
imports mlsd, in a folder holding models/ and images/ (two shared images), as a reader would run it
from the repository root."""
import re
import subprocess
import sys

import pytest

from conftest import DATA, MODELS, REPO, require

DOCS = ["README.md", "doc/tutorial.md"]


def blocks(doc):
    text = (REPO / doc).read_text()
    return [b for b in re.findall(r"```python\n(.*?)```", text, re.S) if re.search(r"^import mlsd", b, re.M)]


def test_the_docs_have_python_examples():
    assert len(blocks("README.md")) >= 1
    assert len(blocks("doc/tutorial.md")) >= 3


@pytest.mark.parametrize("doc,index", [(d, i) for d in DOCS for i in range(len(blocks(d)))])
def test_block_runs(tmp_path, doc, index):
    require(MODELS / "mlsd_512x512_large.onnx")
    (tmp_path / "models").symlink_to(MODELS)
    (tmp_path / "images").mkdir()
    for name in ("building.jpg", "home.jpg"):
        (tmp_path / "images" / name).symlink_to(require(DATA / "images" / name))
    code = blocks(doc)[index]
    before = set(tmp_path.iterdir())
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    print(r.stdout, r.stderr)
    assert r.returncode == 0, r.stderr
    # Every example leaves something a reader can look at.
    written = set(tmp_path.iterdir()) - before
    assert written or r.stdout.strip(), "the example wrote nothing and printed nothing"
    for path in written:
        assert path.stat().st_size > 0, path
    if (tmp_path / "lines.jsonl").exists():
        assert len((tmp_path / "lines.jsonl").read_text().splitlines()) == 2
