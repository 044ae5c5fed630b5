"""Where the product's files are: config/ of the checkout, or share/ltl_locomotion/config installed.

The one lookup of config/ and of the robot's URDF. It stands on pathlib alone (and on
ament_index_python where a ROS install has it) and imports nothing of this project, so every layer
may import it, the pure cores included (pyproject.toml, contract ``cores``).
"""

from pathlib import Path

PACKAGE_NAME = "ltl_locomotion"
_SOURCE_CONFIG = Path(__file__).resolve().parent.parent / "config"


def config_directory() -> Path:
    """The config/ folder: the repository's in a checkout, else share/ltl_locomotion/config (setup.py's data_files)."""
    if _SOURCE_CONFIG.is_dir():
        return _SOURCE_CONFIG
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory  # noqa: PLC0415 (optional: only a ROS install has it)
    except ImportError:
        return _SOURCE_CONFIG
    try:
        return Path(get_package_share_directory(PACKAGE_NAME)) / "config"
    except PackageNotFoundError:
        return _SOURCE_CONFIG


#: The robot, config/robot/biped.urdf: the simulator loads it and the QP models it.
ROBOT_URDF_PATH = config_directory() / "robot" / "biped.urdf"
