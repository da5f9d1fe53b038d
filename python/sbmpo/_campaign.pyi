"""Type stubs of sbmpo._campaign (python/sbmpo/_campaign.py): sbmpo.campaign and sbmpo.Campaign."""
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

from . import Problem, ProblemLike, Result


class Campaign:
    """A finished campaign: summary (the CLI's campaign JSON), records, nominal."""
    summary: Dict[str, Any]
    records: List[Dict[str, Any]]
    nominal: Result
    problem: Problem
    def runs_csv_text(self) -> str: ...


def campaign(problem: ProblemLike, runs: Optional[int] = ..., client: Any = ..., chunk: Optional[int] = ...,
             seed: Optional[int] = ..., open_loop: bool = ..., jobs: Optional[int] = ...,
             shard: Optional[Tuple[int, int]] = ...,
             on_record: Optional[Callable[[Dict[str, Any]], None]] = ...) -> Campaign: ...
def main(argv: Optional[Sequence[str]] = ...) -> int: ...
