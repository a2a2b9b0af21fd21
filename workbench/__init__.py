"""Socratic Workbench: zero-shot LLM task planning for embodied instruction following, made visible."""

__version__ = "0.1.0"
