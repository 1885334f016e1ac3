"""Type stubs of the extension module (python/src/lib.rs)."""

from typing import List, Optional, Tuple

import pyarrow as pa

__version__: str
BUILD_COMMIT: str

class ScenarioError(ValueError):
    """Bad input: the CLI's one-line message; ``field`` names the key, ``value`` the value."""

    field: str
    value: Optional[str]

class Campaign:
    """A campaign flown one part per :meth:`step` (GIL released)."""

    @property
    def cases(self) -> int: ...
    @property
    def cases_done(self) -> int: ...
    def step(self) -> bool: ...
    def finish(self) -> Tuple[List[pa.RecordBatch], str]: ...

def scenario_json(toml_text: Optional[str], sets: List[str]) -> str: ...
def simulate(
    toml_text: Optional[str], sets: List[str], record: bool, command_line: str
) -> Tuple[str, Optional[pa.RecordBatch]]: ...
def corridor(
    toml_text: Optional[str],
    sets: List[str],
    speeds: str,
    fpas: str,
    theoretical_tol_deg: float,
    command_line: str,
) -> Tuple[pa.RecordBatch, pa.RecordBatch]: ...
def montecarlo(
    toml_text: Optional[str],
    sets: List[str],
    cases: int,
    seed: int,
    shard: Optional[str],
    batch_cases: int,
    command_line: str,
) -> Campaign: ...
def run_cases(
    toml_text: Optional[str],
    sets: List[str],
    batches: List[pa.RecordBatch],
    shard: Optional[str],
    batch_cases: int,
    command_line: str,
) -> Campaign: ...
def feasibility(
    toml_text: Optional[str],
    sets: List[str],
    v_infinity: Optional[str],
    speeds: Optional[str],
    lift_to_drag: str,
    ballistic_coefficients: Optional[str],
    fpa_bracket: Tuple[float, float],
    theoretical_tol_deg: float,
    command_line: str,
) -> pa.RecordBatch: ...
def aim_json(
    toml_text: Optional[str], sets: List[str], cases: int, seed: int, candidates: int, tol_deg: float
) -> str: ...
def compare_json(
    toml_text: Optional[str],
    sets: List[str],
    modes: List[str],
    cases: int,
    seed: int,
    out: str,
    command_line: str,
) -> str: ...
def sensitivity_json(toml_text: Optional[str], sets: List[str], cases: int, seed: int) -> str: ...
