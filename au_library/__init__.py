"""The shipped FACS library: faces, AUs, expressions and timelines as YAML data files."""

from pathlib import Path

#: Folder of the shipped library (faces/, aus/, expressions/, timelines/).
PATH = Path(__file__).resolve().parent
