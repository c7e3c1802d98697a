"""The offline planner: English instruction + scene (get_info) -> program, with no model and no network.

An honest, rule-based component (labelled "offline planner" wherever it is shown): a lexicon and synonym tables in
lexicon.yaml, clause splitting and slot-filling clause frames (frames.py), referring expressions resolved against
the scene (refer.py), intent handlers over a planning context (plan.py, context.py, intents/), placement computed
from object footprints (placement.py, scene.py), and learned macros used where their bodies fit the plan
(macros.py).
"""

from .core import Interpretation, OfflinePlanner
from .macros import apply_macros, match_at
from .roles import (
           OfflineCoder,
           OfflineDocumenter,
           OfflineEvaluator,
           OfflineSummarizer,
           PlanMemory,
           make_roles,
)

__all__ = [
           "Interpretation",
           "OfflineCoder",
           "OfflineDocumenter",
           "OfflineEvaluator",
           "OfflinePlanner",
           "OfflineSummarizer",
           "PlanMemory",
           "apply_macros",
           "make_roles",
           "match_at",
]
