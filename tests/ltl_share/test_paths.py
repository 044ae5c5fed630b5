"""ltl_share.paths: config/ of the checkout, else the installed share folder (ament index)."""

from pathlib import Path

import ltl_share.paths as paths

REPOSITORY = Path(__file__).resolve().parents[2]


def test_a_checkout_reads_its_own_config_folder_and_urdf():
    assert paths.config_directory() == REPOSITORY / "config"
    assert paths.ROBOT_URDF_PATH == REPOSITORY / "config" / "robot" / "biped.urdf"
    assert paths.ROBOT_URDF_PATH.is_file()


def test_an_install_without_the_checkout_finds_config_in_the_package_share_folder(tmp_path, monkeypatch):
    # The layout setup.py's data_files install (and colcon's ament_python build): an ament index
    # marker and share/ltl_locomotion/config.
    marker = tmp_path / "share" / "ament_index" / "resource_index" / "packages" / paths.PACKAGE_NAME
    marker.parent.mkdir(parents=True)
    marker.write_text("")
    installed = tmp_path / "share" / paths.PACKAGE_NAME / "config"
    (installed / "robot").mkdir(parents=True)
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path))
    monkeypatch.setattr(paths, "_SOURCE_CONFIG", tmp_path / "no_checkout" / "config")
    assert paths.config_directory() == installed


def test_without_checkout_or_install_the_checkout_path_is_returned_for_the_error_to_name(tmp_path, monkeypatch):
    missing = tmp_path / "no_checkout" / "config"
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(tmp_path))
    monkeypatch.setattr(paths, "_SOURCE_CONFIG", missing)
    assert paths.config_directory() == missing
