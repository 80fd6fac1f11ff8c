"""Setup studies: a base ride and factors, expanded by a design into cases
(`spec`), ridden in a pool of processes into a result store that survives
a kill (`runner`, `store`), one tidy row of metrics per run.

    study = tirelab.study.Study.load("fork.yaml")
    table = study.run()          # pandas, one row per case
"""

from .runner import metrics, run
from .spec import Case, Study
from .store import Store

__all__ = ["Case", "Study", "Store", "metrics", "run"]
