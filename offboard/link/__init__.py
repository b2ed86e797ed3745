"""MAVLink link to the autopilot: URLs, vehicle state, the pymavlink and MAVSDK backends."""
from .state import VehicleState
from .url import LinkError, LinkUrl, parse_url

__all__ = ["VehicleState", "LinkError", "LinkUrl", "parse_url", "open_link"]


def open_link(url: str, backend: str = "pymavlink", **kw):
    """Open a link with the chosen backend ('pymavlink' or 'mavsdk')."""
    if backend == "pymavlink":
        from .mavlink_link import MavlinkLink
        return MavlinkLink(url, **kw).open()
    if backend == "mavsdk":
        from .mavsdk_link import MavsdkLink
        return MavsdkLink(url, **kw).open()
    raise LinkError(f"unknown backend {backend!r} (pymavlink, mavsdk)")
