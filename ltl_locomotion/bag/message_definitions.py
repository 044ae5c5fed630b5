"""Message definitions and type hashes for MCAP schemas, as rosbag2 writes them.

rosbag2 stores for each type the ``.msg`` text followed, for every type it depends on, by a
line of 80 ``=``, a line ``MSG: pkg/Type`` and that type's ``.msg`` text (encoding
``ros2msg``). The dependency closure and the ``RIHS01_`` type hash both come from the
``share/<pkg>/msg/<Type>.json`` files written by rosidl_generator_type_description, which the
ROS wheels and the project's interface package install next to the ``.msg`` sources.
"""

import json
import os
import sys
from dataclasses import dataclass
from functools import lru_cache
from typing import List, Sequence, Tuple

from ltl_locomotion.bag.exceptions import InvalidTypeNameError, MessageDefinitionNotFoundError

SCHEMA_ENCODING = "ros2msg"
MESSAGE_ENCODING = "cdr"
DEFINITION_SEPARATOR = "=" * 80


@dataclass(frozen=True)
class MessageDefinition:
    """A schema ready for an MCAP Schema record.

    type_name: full ROS 2 name ``pkg/msg/Type``; text: the rosbag2 ``ros2msg`` schema data;
    type_hash: ``RIHS01_<sha256 hex>`` of the type description (REP 2011).
    """

    type_name: str
    text: str
    type_hash: str


def split_type_name(type_name: str) -> Tuple[str, str, str]:
    """Split ``pkg/msg/Type`` into (pkg, 'msg', Type); raise InvalidTypeNameError otherwise."""
    parts = type_name.split("/")
    if len(parts) != 3 or not all(parts):
        raise InvalidTypeNameError(type_name)
    return parts[0], parts[1], parts[2]


def share_directories() -> List[str]:
    """The share/ directories searched, in ament order: AMENT_PREFIX_PATH entries, then sys.prefix."""
    prefixes = [p for p in os.environ.get("AMENT_PREFIX_PATH", "").split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    directories = []
    for prefix in prefixes:
        share = os.path.join(prefix, "share")
        if os.path.isdir(share) and share not in directories:
            directories.append(share)
    return directories


def _find_interface_file(type_name: str, extension: str, directories: Sequence[str]) -> str:
    package, kind, short_name = split_type_name(type_name)
    for share in directories:
        candidate = os.path.join(share, package, kind, short_name + extension)
        if os.path.isfile(candidate):
            return candidate
    raise MessageDefinitionNotFoundError(type_name, list(directories))


def _read_text(path: str) -> str:
    with open(path, encoding="utf-8") as handle:
        return handle.read()


@lru_cache(maxsize=None)
def load_message_definition(type_name: str) -> MessageDefinition:
    """Build the rosbag2 ``ros2msg`` schema text and RIHS01 hash of ``type_name``.

    Dependencies are listed in the order of ``referenced_type_descriptions`` of the type
    description (sorted by name, as rosidl writes them), each exactly once.
    """
    directories = share_directories()
    description_path = _find_interface_file(type_name, ".json", directories)
    with open(description_path, encoding="utf-8") as handle:
        description = json.load(handle)
    type_hash = ""
    for entry in description.get("type_hashes", []):
        if entry.get("type_name") == type_name:
            type_hash = entry.get("hash_string", "")
            break
    referenced = description["type_description_msg"]["referenced_type_descriptions"]
    parts = [_read_text(_find_interface_file(type_name, ".msg", directories)).rstrip("\n")]
    for reference in referenced:
        dependency = reference["type_name"]
        package, _, short_name = split_type_name(dependency)
        dependency_text = _read_text(_find_interface_file(dependency, ".msg", directories)).rstrip("\n")
        parts.append(f"{DEFINITION_SEPARATOR}\nMSG: {package}/{short_name}\n{dependency_text}")
    return MessageDefinition(type_name=type_name, text="\n".join(parts) + "\n", type_hash=type_hash)
