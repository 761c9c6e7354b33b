"""The interactive window: logic.py (camera maths, keys, status text; no GL) and window.py (GL and events)."""
