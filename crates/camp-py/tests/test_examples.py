"""The documented example runs and draws its figure."""

import pathlib
import runpy
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_the_plan_and_draw_example_writes_its_figure(tmp_path, monkeypatch, capsys):
    output = tmp_path / "plan.png"
    monkeypatch.setattr(sys, "argv", ["plan_and_draw.py", str(output)])
    runpy.run_path(str(ROOT / "docs" / "python" / "plan_and_draw.py"), run_name="__main__")
    assert output.stat().st_size > 10_000
    assert "solved" in capsys.readouterr().out


def test_the_readme_example_runs(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    readme = (ROOT / "README.md").read_text()
    code = readme.split("```python\n", 1)[1].split("```", 1)[0]
    assert len(code.strip().splitlines()) <= 12
    monkeypatch.chdir(ROOT)
    exec(code.replace('"plan.png"', repr(str(tmp_path / "plan.png"))), {})
    assert (tmp_path / "plan.png").stat().st_size > 10_000
