"""Reading nmpc-montecarlo output folders for the figure scripts: runs.csv (one row per run, the columns of
doc/robustness.md, e.g. success, solve_failures, steps_without_measurement) and summary.json, and the command line
of each script (campaign folders and one option: --out FILE, --out-dir DIR)."""
import csv
import json
import os

from safe_input import open_text
from safe_output import Refused


def load_campaign(d):
    """(name, rows, summary) of the campaign folder d: the controller of summary.json (the folder's name without
    one), the runs.csv rows as dicts, and summary.json ({} when it is missing or unreadable)."""
    with open_text(os.path.join(d, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
    name = os.path.basename(os.path.normpath(d))
    summary = {}
    try:
        with open_text(os.path.join(d, "summary.json")) as f:
            summary = json.load(f)
        name = summary.get("controller", name)
    except (Refused, ValueError):
        pass
    return name, rows, summary


def campaign_arguments(argv, option, load):
    """(value of option or None, the campaign folders, load(folder) of each) from the command line argv; the folders
    and data are None when no folder is given (the caller prints its usage)."""
    value, dirs = take_option(argv, option)
    if not dirs:
        return value, None, None
    return value, dirs, [load(d) for d in dirs]


def take_option(argv, option):
    """(value, the other arguments): the value after option in argv (None without it)."""
    if option not in argv:
        return None, argv
    i = argv.index(option)
    return argv[i + 1], argv[:i] + argv[i + 2:]
