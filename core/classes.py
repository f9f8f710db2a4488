"""Class codes of the output contract (docs/method.md section 2).

Codes above 31 need LAS point formats 6-10 (8-bit classification).
"""

__all__ = ["ROAD", "SIDEWALK", "CURB", "TREAD", "RISER", "RAMP", "OTHER", "UNCLASSIFIED",
           "CLASS_NAMES", "CLASS_CODES", "GROUND_CLASSES"]

UNCLASSIFIED = 0  # ASPRS "created, never classified": a scan before Urban Ground ran
OTHER = 1  # walls, facades, vegetation, cars, street furniture, noise
ROAD = 11  # ASPRS "road surface"
SIDEWALK = 64
CURB = 65
TREAD = 66
RISER = 67
RAMP = 68

#: code -> name, in the order the reports list them
CLASS_NAMES = {
    ROAD: "road",
    SIDEWALK: "sidewalk",
    CURB: "curb",
    TREAD: "tread",
    RISER: "riser",
    RAMP: "ramp",
    OTHER: "other",
}
CLASS_CODES = {name: code for code, name in CLASS_NAMES.items()}
GROUND_CLASSES = (ROAD, SIDEWALK, CURB, TREAD, RISER, RAMP)
