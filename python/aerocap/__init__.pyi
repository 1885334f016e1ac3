"""Type stubs of the public API (python/aerocap/__init__.py)."""

import os
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple, Union

import pyarrow as pa

from ._native import BUILD_COMMIT as BUILD_COMMIT
from ._native import ScenarioError as ScenarioError
from ._native import __version__ as __version__

ScenarioLike = Union[str, os.PathLike, Mapping[str, Any], None]
BATCH_CASES: int
Progress = Union[None, bool, Callable[[int, int], Any]]

def categorical(table: pa.Table) -> pa.Table: ...

def scenario(scenario: ScenarioLike = ..., overrides: Optional[Mapping[str, Any]] = ...) -> Dict[str, Any]: ...
def simulate(scenario: ScenarioLike = ..., overrides: Optional[Mapping[str, Any]] = ...) -> Dict[str, Any]: ...
def trajectory(scenario: ScenarioLike = ..., overrides: Optional[Mapping[str, Any]] = ...) -> pa.Table: ...
def corridor(
    speeds: Union[Tuple[float, float, float], str],
    fpas: Union[Tuple[float, float, float], str],
    scenario: ScenarioLike = ...,
    overrides: Optional[Mapping[str, Any]] = ...,
    theoretical_tol_deg: float = ...,
) -> Tuple[pa.Table, pa.Table]: ...
def montecarlo(
    cases: int,
    seed: int,
    scenario: ScenarioLike = ...,
    overrides: Optional[Mapping[str, Any]] = ...,
    shard: Optional[str] = ...,
    progress: Progress = ...,
) -> pa.Table: ...
def montecarlo_summary(
    cases: int,
    seed: int,
    scenario: ScenarioLike = ...,
    overrides: Optional[Mapping[str, Any]] = ...,
    shard: Optional[str] = ...,
    progress: Progress = ...,
) -> Tuple[pa.Table, Dict[str, Any]]: ...
def run_cases(
    table: Any,
    scenario: ScenarioLike = ...,
    overrides: Optional[Mapping[str, Any]] = ...,
    progress: Progress = ...,
) -> pa.Table: ...
def feasibility(
    lift_to_drag: Union[Tuple[float, float, float], str],
    speeds: Optional[Union[Tuple[float, float, float], str]] = ...,
    v_infinity: Optional[Union[Tuple[float, float, float], str]] = ...,
    ballistic_coefficients: Optional[Union[Tuple[float, float, float], str]] = ...,
    scenario: ScenarioLike = ...,
    overrides: Optional[Mapping[str, Any]] = ...,
    fpa_bracket: Tuple[float, float] = ...,
    theoretical_tol_deg: float = ...,
) -> pa.Table: ...
def aim(
    scenario: ScenarioLike = ...,
    overrides: Optional[Mapping[str, Any]] = ...,
    cases: int = ...,
    seed: int = ...,
    candidates: int = ...,
    tol_deg: float = ...,
) -> Dict[str, Any]: ...
def compare(
    modes: Sequence[str] = ...,
    cases: int = ...,
    seed: int = ...,
    scenario: ScenarioLike = ...,
    overrides: Optional[Mapping[str, Any]] = ...,
    out: Optional[Union[str, os.PathLike]] = ...,
) -> Tuple[Dict[str, pa.Table], Dict[str, Any]]: ...
def sensitivity(
    scenario: ScenarioLike = ...,
    overrides: Optional[Mapping[str, Any]] = ...,
    cases: int = ...,
    seed: int = ...,
) -> Dict[str, Any]: ...
