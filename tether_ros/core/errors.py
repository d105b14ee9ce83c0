"""Exception classes of the core; each names the offending parameter or request."""

from __future__ import annotations


class ModelParameterError(ValueError):
    """A model description parameter is non-physical, non-finite or inconsistent."""

    def __init__(self, parameter: str, value: object, requirement: str) -> None:
        self.parameter = parameter
        self.value = value
        self.requirement = requirement
        super().__init__(f"{parameter} = {value!r}: {requirement}")


class IntegratorSettingsError(ValueError):
    """An integrator setting (method, tolerance, step) is not usable."""

    def __init__(self, parameter: str, value: object, requirement: str) -> None:
        self.parameter = parameter
        self.value = value
        super().__init__(f"{parameter} = {value!r}: {requirement}")


class StateValueError(ValueError):
    """A state or control value is non-finite or outside what the model accepts."""

    def __init__(self, parameter: str, value: object, requirement: str) -> None:
        self.parameter = parameter
        self.value = value
        super().__init__(f"{parameter} = {value!r}: {requirement}")


class ControlLimitError(StateValueError):
    """A commanded actuator value exceeds its limit."""


class EventRefusedError(ValueError):
    """A payload event cannot be applied to the current configuration."""

    def __init__(self, parameter: str, reason: str) -> None:
        self.parameter = parameter
        self.reason = reason
        super().__init__(f"{parameter}: {reason}")
