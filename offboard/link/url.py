"""Connection URLs as the field writes them, parsed once.

    udpin://0.0.0.0:14540     listen for the autopilot (PX4 SITL's API port)
    udpout://192.168.1.2:14580  send to a known address
    serial:///dev/ttyACM0:921600
    udp://:14540              MAVSDK's older spelling of udpin
"""
from __future__ import annotations

from dataclasses import dataclass

MIN_BAUD, MAX_BAUD = 1200, 4_000_000     # what Linux UARTs (and PX4's SER_TELx_BAUD) offer


class LinkError(Exception):
    """A connection problem, with a message fit for the user."""


@dataclass(frozen=True)
class LinkUrl:
    scheme: str          # 'udpin' | 'udpout' | 'serial'
    host: str = ""
    port: int = 0
    device: str = ""
    baud: int = 0
    text: str = ""

    def pymavlink_device(self) -> str:
        """The device string pymavlink.mavutil.mavlink_connection expects."""
        if self.scheme == "serial":
            return self.device
        return f"{self.scheme}:{self.host}:{self.port}"

    def mavsdk_url(self) -> str:
        """The URL MAVSDK 4 expects (it reads udpin/udpout/serial itself)."""
        if self.scheme == "serial":
            return f"serial://{self.device}:{self.baud}"
        return f"{self.scheme}://{self.host}:{self.port}"


def _host_port(rest: str, text: str) -> tuple[str, int]:
    host, sep, port_s = rest.rpartition(":")
    if not sep or not port_s.isdigit():
        raise LinkError(f"connect URL {text!r}: expected HOST:PORT after the scheme")
    port = int(port_s)
    if not 0 <= port <= 65535:
        raise LinkError(f"connect URL {text!r}: port {port} out of range 0..65535")
    return host, port


def parse_url(text: str) -> LinkUrl:
    """Parse a connection URL; raise LinkError naming what is wrong."""
    scheme, sep, rest = str(text).partition("://")
    if not sep:
        raise LinkError(f"connect URL {text!r}: expected SCHEME://..., e.g. udpin://0.0.0.0:14540")
    scheme = scheme.lower()
    if scheme in ("udpin", "udp"):
        host, port = _host_port(rest, text)
        return LinkUrl("udpin", host or "0.0.0.0", port, text=text)
    if scheme == "udpout":
        host, port = _host_port(rest, text)
        if not host or port == 0:
            raise LinkError(f"connect URL {text!r}: udpout needs a host and a non-zero port")
        return LinkUrl("udpout", host, port, text=text)
    if scheme == "serial":
        device, sep, baud_s = rest.rpartition(":")
        if not sep or not baud_s.isdigit() or not device.startswith("/"):
            raise LinkError(f"connect URL {text!r}: expected serial:///dev/NAME:BAUD, e.g. serial:///dev/ttyS1:921600")
        baud = int(baud_s)
        if not MIN_BAUD <= baud <= MAX_BAUD:
            raise LinkError(f"connect URL {text!r}: baud {baud} out of range {MIN_BAUD}..{MAX_BAUD}")
        return LinkUrl("serial", device=device, baud=baud, text=text)
    raise LinkError(f"connect URL {text!r}: unknown scheme {scheme!r} (udpin, udpout, serial)")
