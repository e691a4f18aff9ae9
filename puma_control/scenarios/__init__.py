"""The source report's studies as named scenarios (``puma-control list`` / ``run NAME``)."""

from puma_control.scenarios import computed_torque  # noqa: F401  (registers its scenarios)
from puma_control.scenarios.registry import Scenario, ScenarioRun, get_scenario, scenario, scenarios

__all__ = ["Scenario", "ScenarioRun", "get_scenario", "scenario", "scenarios"]
