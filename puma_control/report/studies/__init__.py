"""The source report's studies (``puma-control list`` / ``run NAME`` / ``reproduce``).

Importing this package imports every module in it; a module that describes a study
registers it with :func:`~puma_control.report.registry.register` (see that module for the
declarative :class:`~puma_control.report.registry.Study`), so a new study needs a new module
here and no edit elsewhere.
"""

import importlib
import pkgutil

from puma_control.report.registry import (
    Scenario,
    ScenarioRun,
    Study,
    StudyRun,
    get_scenario,
    get_study,
    register,
    scenarios,
    studies,
)

for _module in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
    importlib.import_module(f"{__name__}.{_module.name}")

__all__ = [
    "Scenario",
    "ScenarioRun",
    "Study",
    "StudyRun",
    "get_scenario",
    "get_study",
    "register",
    "scenarios",
    "studies",
]
