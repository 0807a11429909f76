"""``fjdsc.report.provenance``: paths shown portably."""

from __future__ import annotations

from pathlib import Path

from fjdsc.report.provenance import PACKAGE_DIR, shown_path


def test_shown_path_is_relative_or_names_its_root(tmp_path):
    """Paths in the report folder are relative; the package's, site-packages' and others' are never absolute."""
    import sysconfig

    assert shown_path(tmp_path / "baseline" / "config.yaml", tmp_path) == "baseline/config.yaml"
    assert shown_path(tmp_path, tmp_path) == "<report folder>"
    assert shown_path(PACKAGE_DIR / "bundled" / "x.urdf", tmp_path) == "fjdsc/bundled/x.urdf"
    site = Path(sysconfig.get_paths()["purelib"])
    if not PACKAGE_DIR.is_relative_to(site):
        assert shown_path(site / "cmeel.prefix" / "a.urdf", tmp_path) == "<site-packages>/cmeel.prefix/a.urdf"
    assert shown_path("/nowhere/robots/arm.urdf", tmp_path) == "<elsewhere>/arm.urdf"
