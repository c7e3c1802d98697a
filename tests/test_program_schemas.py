"""The primitive schemas as data: names, ranges and object roles the validator relies on."""

from skillcomposer.program.schemas import FunctionSchema, SchemaStore, load_primitives


def test_five_primitives_with_seed_names():
    store = SchemaStore()
    assert store.names == ["get_info", "move_to_object", "grasp_object", "release_object", "move_to_position"]
    assert store.get("move_to_position").param_names == ["x", "y", "z", "duration", "relative"]


def test_ranges_and_roles_are_loaded():
    store = SchemaStore()
    duration = store.get("move_to_object").param("duration")
    assert (duration.exclusive_minimum, duration.maximum) == (0.0, 60.0)
    lift = store.get("grasp_object").param("lift_height")
    assert (lift.minimum, lift.maximum) == (0.0, 0.5)
    assert store.get("grasp_object").param("name").refers_to == "object"
    assert store.get("move_to_object").param("name").refers_to == "object_or_target"
    assert store.get("get_info").param("name").refers_to == "object_query"


def test_openai_form_has_standard_keywords_only_and_reads_back():
    for schema in load_primitives():
        spec = schema.to_openai()
        props = spec["function"]["parameters"]["properties"]
        assert all(not key.startswith("x-") for p in props.values() for key in p)
        again = FunctionSchema.from_openai(spec)
        assert [(p.name, p.type, p.default if p.has_default else "-", p.minimum, p.maximum, p.exclusive_minimum)
                for p in again.params] == \
               [(p.name, p.type, p.default if p.has_default else "-", p.minimum, p.maximum, p.exclusive_minimum)
                for p in schema.params]
    assert SchemaStore().get("move_to_object").to_openai()["function"]["parameters"]["properties"]["duration"][
        "exclusiveMinimum"] == 0.0


def test_axes_are_described():
    for name in ("move_to_object", "move_to_position", "get_info"):
        assert "z" in SchemaStore().get(name).description and "up" in SchemaStore().get(name).description
