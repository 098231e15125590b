"""Fuzz cases that fail on main today, by root cause (issue #31).

The suite does not fail on these; it reports one that passes again as "fixed", and that
name should then be deleted here. When a root cause is fixed, delete its whole block.
KNOWN_FAILURES is for the plain build; the sanitizer build skips those cases and expects
KNOWN_SANITIZER_FAILURES instead: cases that pass in the plain build but fail under
AddressSanitizer or UndefinedBehaviorSanitizer.

An entry, until its fix lands (the comment says why the cases fail):
    # Colours up to 3e38 overflow to Inf where they enter the film.
    **_cause("colours near the float limit reach the film as Inf",
             "material/emission/3e38",
             "world/background/3e38"),
"""


def _cause(description, *names):
    return dict.fromkeys(names, description)


KNOWN_FAILURES = {
}

KNOWN_SANITIZER_FAILURES = {
}
