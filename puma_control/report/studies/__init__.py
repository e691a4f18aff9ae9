"""The source report's studies as named scenarios (``puma-control list`` / ``run NAME``).

Every module of this package other than ``registry`` and ``common`` defines scenarios with
the :func:`~puma_control.report.registry.scenario` decorator; importing the package
imports them all, so a new study only needs a new module here.
"""

import importlib
import pkgutil

from puma_control.report.registry import Scenario, ScenarioRun, get_scenario, scenario, scenarios

for _module in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
    if _module.name != "__init__":
        importlib.import_module(f"{__name__}.{_module.name}")

__all__ = ["Scenario", "ScenarioRun", "get_scenario", "scenario", "scenarios"]
