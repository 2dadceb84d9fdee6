"""The ROS 2 message definitions an exported run uses, written once, as data.

Each entry is the ``.msg`` text of one type as ROS 2 Humble's ``common_interfaces``,
``rcl_interfaces`` and ``geometry2`` define it (comments left out; constants kept), with every
field type spelled ``package/Type``. :func:`definition` joins a type's text with those of all the
types it uses, in the form rosbag2 stores in an MCAP schema (a line of 80 ``=`` and ``MSG:
package/Type`` before each dependency), which ``mcap_ros2``, ``rosbags``, Foxglove and
``ros2 bag`` all read.
"""

from __future__ import annotations

import functools
import re

__all__ = ["DEFINITIONS", "definition", "schema_name"]

#: ``package/Type`` -> its own ``.msg`` text (no dependencies).
DEFINITIONS: dict[str, str] = {
    "builtin_interfaces/Time": """\
int32 sec
uint32 nanosec
""",
    "builtin_interfaces/Duration": """\
int32 sec
uint32 nanosec
""",
    "std_msgs/Header": """\
builtin_interfaces/Time stamp
string frame_id
""",
    "std_msgs/String": """\
string data
""",
    "std_msgs/Bool": """\
bool data
""",
    "std_msgs/ColorRGBA": """\
float32 r
float32 g
float32 b
float32 a
""",
    "std_msgs/MultiArrayDimension": """\
string label
uint32 size
uint32 stride
""",
    "std_msgs/MultiArrayLayout": """\
std_msgs/MultiArrayDimension[] dim
uint32 data_offset
""",
    "std_msgs/Float64MultiArray": """\
std_msgs/MultiArrayLayout layout
float64[] data
""",
    "geometry_msgs/Point": """\
float64 x
float64 y
float64 z
""",
    "geometry_msgs/Quaternion": """\
float64 x
float64 y
float64 z
float64 w
""",
    "geometry_msgs/Vector3": """\
float64 x
float64 y
float64 z
""",
    "geometry_msgs/Pose": """\
geometry_msgs/Point position
geometry_msgs/Quaternion orientation
""",
    "geometry_msgs/PoseStamped": """\
std_msgs/Header header
geometry_msgs/Pose pose
""",
    "geometry_msgs/PoseWithCovariance": """\
geometry_msgs/Pose pose
float64[36] covariance
""",
    "geometry_msgs/Twist": """\
geometry_msgs/Vector3 linear
geometry_msgs/Vector3 angular
""",
    "geometry_msgs/TwistStamped": """\
std_msgs/Header header
geometry_msgs/Twist twist
""",
    "geometry_msgs/TwistWithCovariance": """\
geometry_msgs/Twist twist
float64[36] covariance
""",
    "geometry_msgs/Vector3Stamped": """\
std_msgs/Header header
geometry_msgs/Vector3 vector
""",
    "geometry_msgs/Transform": """\
geometry_msgs/Vector3 translation
geometry_msgs/Quaternion rotation
""",
    "geometry_msgs/TransformStamped": """\
std_msgs/Header header
string child_frame_id
geometry_msgs/Transform transform
""",
    "geometry_msgs/Wrench": """\
geometry_msgs/Vector3 force
geometry_msgs/Vector3 torque
""",
    "geometry_msgs/WrenchStamped": """\
std_msgs/Header header
geometry_msgs/Wrench wrench
""",
    "nav_msgs/Odometry": """\
std_msgs/Header header
string child_frame_id
geometry_msgs/PoseWithCovariance pose
geometry_msgs/TwistWithCovariance twist
""",
    "nav_msgs/Path": """\
std_msgs/Header header
geometry_msgs/PoseStamped[] poses
""",
    "tf2_msgs/TFMessage": """\
geometry_msgs/TransformStamped[] transforms
""",
    "sensor_msgs/CompressedImage": """\
std_msgs/Header header
string format
uint8[] data
""",
    "visualization_msgs/UVCoordinate": """\
float32 u
float32 v
""",
    "visualization_msgs/MeshFile": """\
string filename
uint8[] data
""",
    "visualization_msgs/Marker": """\
int32 ARROW=0
int32 CUBE=1
int32 SPHERE=2
int32 CYLINDER=3
int32 LINE_STRIP=4
int32 LINE_LIST=5
int32 CUBE_LIST=6
int32 SPHERE_LIST=7
int32 POINTS=8
int32 TEXT_VIEW_FACING=9
int32 MESH_RESOURCE=10
int32 TRIANGLE_LIST=11
int32 ADD=0
int32 MODIFY=0
int32 DELETE=2
int32 DELETEALL=3
std_msgs/Header header
string ns
int32 id
int32 type
int32 action
geometry_msgs/Pose pose
geometry_msgs/Vector3 scale
std_msgs/ColorRGBA color
builtin_interfaces/Duration lifetime
bool frame_locked
geometry_msgs/Point[] points
std_msgs/ColorRGBA[] colors
string texture_resource
sensor_msgs/CompressedImage texture
visualization_msgs/UVCoordinate[] uv_coordinates
string text
string mesh_resource
visualization_msgs/MeshFile mesh_file
bool mesh_use_embedded_materials
""",
    "visualization_msgs/MarkerArray": """\
visualization_msgs/Marker[] markers
""",
}

_SEPARATOR = "=" * 80
_FIELD_TYPE = re.compile(r"^([a-z][a-z0-9_]*/[A-Z][A-Za-z0-9]*)(?:\[\d*\])?\s", re.MULTILINE)


def _dependencies(name: str) -> list[str]:
    """Every type ``name`` uses, directly or not, depth first, each once (``name`` itself excluded)."""
    seen: list[str] = []

    def visit(type_name: str) -> None:
        for used in _FIELD_TYPE.findall(DEFINITIONS[type_name]):
            if used not in seen and used != name:
                seen.append(used)
                visit(used)

    visit(name)
    return seen


@functools.cache
def definition(name: str) -> str:
    """The full definition of the type ``name`` (``"nav_msgs/Odometry"``) as an MCAP ``ros2msg`` schema holds it.

    Parameters
    ----------
    name : str
        ``package/Type``, a key of :data:`DEFINITIONS`.

    Returns
    -------
    str
        Its own text, then for each type it uses (depth first, each once) a line of 80 ``=``, a line
        ``MSG: package/Type`` and that type's text.

    Raises
    ------
    KeyError
        ``name`` or a type it uses is not in :data:`DEFINITIONS`.
    """
    parts = [DEFINITIONS[name]] + [f"{_SEPARATOR}\nMSG: {used}\n{DEFINITIONS[used]}" for used in _dependencies(name)]
    return "".join(parts)


def schema_name(name: str) -> str:
    """The schema name rosbag2 writes for ``package/Type``: ``package/msg/Type``."""
    package, _, type_name = name.partition("/")
    return f"{package}/msg/{type_name}"
