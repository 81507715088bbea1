"""The robot config file: defaults are the original wiring; every bad value is reported."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

from yolo_robot.body.config import RobotConfig, example_toml, load_config, parse_config
from yolo_robot.errors import ConfigError, YoloError


def test_defaults_are_the_original_wiring_but_the_jewel_on_spi() -> None:
    c = RobotConfig()
    assert c.touch.pin == 16 and c.touch.active_low
    assert c.wheels.pwm_pins == (19, 17, 20)
    assert c.wheels.direction_pins == (26, 27, 21)
    assert c.wheels.frequency == 20.0
    assert c.wheels.watchdog_ms == 200.0
    # The one departure: the jewel's data on GPIO 10 (SPI MOSI), not the original's 12.
    assert (c.lights.pin, c.lights.driver, c.lights.frequency) == (10, "spi", 800_000)
    assert c.lights.order == "GRBW" and c.lights.has_white
    assert c.optical.device == ""


def test_empty_file_and_example_file_give_the_defaults(tmp_path: Path) -> None:
    assert parse_config({}) == RobotConfig(source="<config>")
    f = tmp_path / "robot.toml"
    f.write_text(example_toml())
    assert load_config(f) == RobotConfig(source=str(f))


def test_values_are_read() -> None:
    c = parse_config(
        {
            "touch": {"pin": 5, "pull": "none", "active_low": False},
            "wheels": {"pwm_pins": [2, 3, 4], "reverse": [True, False, False]},
            "lights": {"order": "grb", "count": 15, "max_brightness": 0.5},
            "optical": {"device": "/dev/input/event3", "grab": True},
        }
    )
    assert c.touch.pin == 5 and not c.touch.active_low and c.touch.pull == "none"
    assert c.wheels.pwm_pins == (2, 3, 4) and c.wheels.reverse == (True, False, False)
    assert c.lights.order == "GRB" and not c.lights.has_white and c.lights.count == 15
    assert c.optical.device == "/dev/input/event3" and c.optical.grab


def test_every_problem_is_listed_with_its_key_path() -> None:
    with pytest.raises(ConfigError) as info:
        parse_config(
            {
                "touch": {"pin": 40, "colour": 1},
                "wheels": {"pwm_pins": [19, "x", 99], "frequency": 0},
                "lights": {"order": "RGBX", "count": 0, "frequency": 400_000},
                "optical": {"grab": "yes"},
                "motors": {},
            },
            source="robot.toml",
        )
    err = info.value
    text = str(err)
    for fragment in (
        "robot.toml: touch.pin: must be a BCM GPIO number from 2 to 27, got 40",
        "touch.colour: unknown key",
        "wheels.pwm_pins[1]: must be a BCM GPIO number",
        "wheels.pwm_pins[2]: must be a BCM GPIO number",
        "wheels.frequency: must be a number from 1 to 10000, got 0",
        "lights.order: 'RGBX' is not one of",
        "lights.count: must be a whole number from 1 to 1024, got 0",
        "lights.frequency:",
        "optical.grab: must be true or false",
        "motors: unknown section",
    ):
        assert fragment in text, fragment
    assert len(err.problems) == 10
    assert isinstance(err, YoloError) and isinstance(err, ValueError)


def test_a_pin_used_twice_is_an_error() -> None:
    with pytest.raises(ConfigError, match=r"touch.pin: GPIO 16 is also used by lights.pin"):
        parse_config({"lights": {"pin": 16}})


def test_pull_must_agree_with_active_level() -> None:
    with pytest.raises(ConfigError, match=r"touch\.pull"):
        parse_config({"touch": {"pull": "up", "active_low": False}})


def test_unreadable_and_invalid_files(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        load_config(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[touch\npin = 3")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(bad)


def test_environment_variable_names_the_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    f = tmp_path / "r.toml"
    f.write_text("[touch]\npin = 6\n")
    monkeypatch.setenv("YOLO_ROBOT_CONFIG", str(f))
    assert load_config().touch.pin == 6


def test_example_is_valid_toml() -> None:
    assert set(tomllib.loads(example_toml())) == {"touch", "wheels", "lights", "optical"}


def test_the_optical_sensor_mounting_turns_counts_into_the_robot_frame(tmp_path: Path) -> None:
    from yolo_robot.body.config import OpticalConfig

    f = tmp_path / "robot.toml"
    f.write_text("[optical]\nswap_xy = true\ninvert_y = true\n")
    optical = load_config(f).optical
    assert optical.to_robot(3, 5) == (5, -3)
    assert OpticalConfig().to_robot(3, 5) == (3, 5)  # by default, counts as they come
    f.write_text('[optical]\ninvert_x = "yes"\n')
    with pytest.raises(ConfigError, match=r"optical\.invert_x"):
        load_config(f)


def test_dma_channel_5_is_refused() -> None:
    """rpi_ws281x warns that DMA channel 5 can corrupt the SD card (on a Pi 3)."""
    with pytest.raises(ConfigError, match=r"lights\.dma: channel 5 can corrupt the SD card"):
        parse_config({"lights": {"dma": 5}})
    assert parse_config({"lights": {"dma": 10}}).lights.dma == 10


def test_lights_are_not_required_unless_the_config_says_so() -> None:
    assert not parse_config({}).lights.required
    assert parse_config({"lights": {"required": True}}).lights.required


def test_a_jewel_wired_to_another_pin_keeps_the_pin_driver() -> None:
    """A file written for the original wiring (GPIO 12) keeps working as it did."""
    c = parse_config({"lights": {"pin": 12}})
    assert (c.lights.pin, c.lights.driver, c.lights.dma) == (12, "pin", 10)
    assert parse_config({"lights": {"pin": 10, "driver": "pin"}}).lights.driver == "pin"
    with pytest.raises(ConfigError, match=r"lights.pin: the spi driver sends on MOSI, GPIO 10"):
        parse_config({"lights": {"pin": 12, "driver": "spi"}})
    with pytest.raises(ConfigError, match=r"lights.driver: "):
        parse_config({"lights": {"driver": "dma"}})


def test_the_spi_bus_pins_are_taken_while_the_jewel_is_on_spi() -> None:
    with pytest.raises(ConfigError, match=r"touch.pin: GPIO 11 is also used by the SPI bus's SCLK"):
        parse_config({"touch": {"pin": 11}})
    assert parse_config({"touch": {"pin": 11}, "lights": {"pin": 12}}).touch.pin == 11


def test_the_docs_show_the_example_config_and_the_models_table() -> None:
    """docs/robot.md's config block is the example file; its models table is ``CHIPS``."""
    from yolo_robot.body.pi.detect import CHIPS

    doc = (Path(__file__).resolve().parents[2] / "docs/robot.md").read_text(encoding="utf-8")
    assert f"```toml\n{example_toml()}```" in doc
    rows = [line for line in doc.splitlines() if line.startswith("| `brcm,")]
    table = {}
    for row in rows:
        chip, models, pin_driver, _ = (c.strip() for c in row.strip("|").split("|"))
        table[chip.strip("`")] = (models, pin_driver)
    assert table == CHIPS
