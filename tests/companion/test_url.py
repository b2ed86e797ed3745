"""Connection URLs as the field writes them."""
import pytest

from offboard.link import LinkError, parse_url


@pytest.mark.parametrize("text, device, mavsdk", [
    ("udpin://0.0.0.0:14540", "udpin:0.0.0.0:14540", "udpin://0.0.0.0:14540"),
    ("udp://:14540", "udpin:0.0.0.0:14540", "udpin://0.0.0.0:14540"),
    ("udpout://10.0.0.2:14580", "udpout:10.0.0.2:14580", "udpout://10.0.0.2:14580"),
    ("serial:///dev/ttyACM0:921600", "/dev/ttyACM0", "serial:///dev/ttyACM0:921600"),
])
def test_parse(text, device, mavsdk):
    u = parse_url(text)
    assert u.pymavlink_device() == device and u.mavsdk_url() == mavsdk


@pytest.mark.parametrize("text", ["", "14540", "tcp://1.2.3.4:5", "udpin://host", "udpin://h:99999",
                                  "udpout://:0", "serial://ttyACM0:57600", "serial:///dev/ttyACM0"])
def test_bad_urls_say_what_is_wrong(text):
    with pytest.raises(LinkError, match="connect URL"):
        parse_url(text)
