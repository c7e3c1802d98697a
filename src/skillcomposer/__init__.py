"""SkillComposer: natural-language robot programming that learns reusable skills."""

__version__ = "0.1.0"
