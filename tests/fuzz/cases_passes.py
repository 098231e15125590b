"""Light path expressions, checked alone (check_light_path_expression, which the UI calls on
every edit) and compiled into a render (a PATH pass of a Session), and the list of
requested passes (RenderSettings(passes=...): names, kinds, duplicates, structure)."""
import threading

from fuzz_support import Violation, case, every_pass, quad_scene, render, rng_for, settings

RANDOM_EXPRESSIONS = 60
SMALL_STACK = 1 << 20
# Tokens random expressions are drawn from: every construct of the syntax, and junk.
LPE_TOKENS = ("C", "E", "R", "T", "L", "O", "B", "D", "G", "S", "V", ".", " ", "|", "(", ")", "*", "+", "?",
              "{2}", "{1,3}", "{2,}", "{", "}", "[", "]", "[^", "<", ">", "<R.>", "<T[DG]>", "'x'", "'", "^", ",",
              "\\", "é", "\0", "9")

# ---- light path expressions -------------------------------------------------------------


def nested(depth):
    return "C " + "(" * depth + "D" + ")" * depth + " L"


def blow_up_expressions():
    """Expressions whose parse or compilation is deep, exponential or long, by label."""
    for depth in (10, 1000, 10_000, 100_000):
        yield f"nested_parentheses_{depth}", nested(depth)
    yield "open_parentheses_100000", "C " + "(" * 100_000
    for n in (1, 2, 4, 8, 12, 14, 20, 24, 32, 64):
        yield f"any_then_{n}_any", f"C .* D .{{{n}}} L"
    yield "nested_repeats_64_cubed", "C ((D{64}){64}){64} L"
    yield "repeat_1000000", "C D{1000000} L"
    yield "repeat_2_31", "C D{2147483648} L"
    yield "repeat_20_digits", "C D{99999999999999999999} L"
    yield "repeat_range_reversed", "C D{3,1} L"
    yield "repeat_0", "C D{0} L"
    yield "star_of_star", "C ((.*)*)* L"
    yield "star_repeat_64", "C (.*){64} L"
    for events in (1000, 8000, 50_000):
        yield f"sequence_{events}_events", "C " + "D " * events + "L"
    yield "alternation_10000", "C (" + "|".join(["D"] * 10_000) + ") L"
    yield "set_100000", "C [" + "D" * 100_000 + "] L"


def odd_text_expressions():
    """Empty, non-ASCII and invalid UTF-8 expressions (bytes pass through as they are)."""
    yield "empty", ""
    yield "blank", "   "
    yield "camera_only", "C"
    yield "non_ascii", "C D é L"
    yield "emoji", "C 🙂 L"
    yield "non_ascii_in_group", "C <Ré> L"
    yield "non_ascii_label", "C 'é' L"
    yield "surrogate", "C \udcff L"
    yield "nul", "C \0 L"
    yield "invalid_utf8", b"C \xff\xfe L"
    yield "truncated_utf8", b"C D \xc3"
    yield "encoded_surrogate", b"C \xed\xa0\x80 L"
    yield "error_after_non_ascii", "C ééé (L"
    yield "unterminated_label", "C 'abc"
    yield "megabyte_junk", "C " + "é" * 500_000


def random_expressions():
    for index in range(RANDOM_EXPRESSIONS):
        rng = rng_for(f"lpe/random/{index}")
        tokens = rng.choice(LPE_TOKENS, size=int(rng.integers(1, 40)))
        yield f"random_{index:03d}", "C " + "".join(tokens)


def check_expression(core, expression):
    """check_light_path_expression answers (ok, message, position); a refusal must say why."""
    ok, message, position = core.check_light_path_expression(expression)
    if not ok and not message:
        raise Violation(f"refused without a message (position {position})")


def render_expression(core, expression):
    scene = quad_scene(core)
    render(core, scene, settings(core, passes=[("Fuzzed", "PATH", expression)]))


def in_small_thread(core, function, expression):
    """Runs function(core, expression) in a thread with a 1 MiB stack, as small as the
    threads some hosts run Python on; re-raises what it raised."""
    errors = []

    def run():
        try:
            function(core, expression)
        except BaseException as error:  # noqa: B036 - handed to the caller
            errors.append(error)

    previous = threading.stack_size(SMALL_STACK)
    try:
        thread = threading.Thread(target=run)
        thread.start()
    finally:
        threading.stack_size(previous)
    thread.join()
    if errors:
        raise errors[0]


def expression_cases():
    expressions = [*blow_up_expressions(), *odd_text_expressions(), *random_expressions()]
    for label, expression in expressions:
        yield case(f"lpe/check/{label}", check_expression, expression=expression)
        yield case(f"lpe/pass/{label}", render_expression, expression=expression)
    for depth in (1000, 10_000):
        for label, function in {"check": check_expression, "pass": render_expression}.items():
            yield case(f"lpe/{label}_in_1mib_thread/nested_parentheses_{depth}", in_small_thread,
                       function=function, expression=nested(depth))


# ---- requested passes -------------------------------------------------------------------


def render_passes(core, passes, **overrides):
    render(core, quad_scene(core), settings(core, passes=passes, **overrides))


def render_every_pass(core, **overrides):
    render(core, quad_scene(core), settings(core, passes=every_pass(core), **overrides))


def pass_list_variants():
    yield "duplicate_path_names", [("A", "PATH", "C L"), ("A", "PATH", "C B")]
    yield "duplicate_cycles_pass", [("DiffCol", "DiffCol", ""), ("DiffCol", "DiffCol", "")]
    yield "same_kind_two_names", [("X", "DiffCol", ""), ("Y", "DiffCol", "")]
    yield "name_combined", [("Combined", "PATH", "C L")]
    yield "name_internal_diffcol", [("__DiffCol", "PATH", "C D L")]
    yield "name_internal_with_diffcol", [("__DiffCol", "PATH", "C D L"), ("DiffCol", "DiffCol", "")]
    yield "name_of_other_kind", [("DiffDir", "DiffCol", "")]
    yield "name_empty", [("", "PATH", "C L")]
    yield "name_megabyte", [("n" * 1_000_000, "PATH", "C L")]
    yield "name_non_ascii", [("Diffus é ☃", "PATH", "C D L")]
    yield "name_surrogate", [("\udcff", "PATH", "C L")]
    yield "name_int", [(42, "PATH", "C L")]
    yield "expression_none", [("A", "PATH", None)]
    yield "kind_empty", [("A", "", "")]
    yield "kind_lowercase", [("A", "diffdir", "")]
    yield "kind_trailing_space", [("A", "PATH ", "C L")]
    yield "cycles_kind_with_expression", [("A", "Depth", "C (L")]
    yield "path_passes_64", [(f"P{i}", "PATH", "C L") for i in range(64)]
    yield "path_passes_65", [(f"P{i}", "PATH", "C L") for i in range(65)]
    yield "thousand_cycles_passes", [(f"D{i}", "DiffDir", "") for i in range(1000)]
    yield "tuple_of_2", [("A", "PATH")]
    yield "tuple_of_4", [("A", "PATH", "C L", 1)]
    yield "str", "abc"
    yield "int", 42
    yield "dict", {"A": ("A", "PATH", "C L")}
    yield "generator", (p for p in [("A", "PATH", "C L")])


def pass_cases():
    for label, passes in pass_list_variants():
        yield case(f"passes/{label}", render_passes, passes=passes, wrong_type=label == "int")
    yield case("passes/every_pass_transparent_film", render_every_pass, film_transparent=True)
    yield case("passes/every_pass_adaptive", render_every_pass, use_adaptive_sampling=True, samples=16)


def cases():
    yield from expression_cases()
    yield from pass_cases()
