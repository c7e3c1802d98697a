import pytest

from skillcomposer.config import VARIANTS, ConfigError, LLMSettings, LoopSettings, apply_variant, load_config


def cfg(flags=None, env=None, path=None):
    return load_config(flags or {}, env=env or {}, config_path=path)


def test_defaults_are_offline_full_with_dry_run(tmp_path, monkeypatch):
    monkeypatch.setenv("HOME", str(tmp_path))  # no ~/.config file
    c = cfg()
    assert c.llm.backend == "offline" and c.llm.label == "offline planner"
    assert (c.loop.max_attempts, c.loop.evaluator, c.loop.learning, c.loop.dry_run) == (5, True, True, True)
    assert c.loop.variant == "full" and c.scene == "objects"


def test_precedence_flags_over_env_over_file(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("llm: {backend: openai, model: from-file, base_url: 'http://file/v1', timeout: 7}\nscene: feeding\n")
    c = cfg(path=f)
    assert (c.llm.model, c.llm.base_url, c.llm.timeout, c.scene) == ("from-file", "http://file/v1", 7.0, "feeding")
    c = cfg(env={"SKILLCOMPOSER_MODEL": "from-env"}, path=f)
    assert c.llm.model == "from-env" and c.llm.base_url == "http://file/v1"
    c = cfg({"model": "from-flag", "scene": "bananas"}, env={"SKILLCOMPOSER_MODEL": "from-env"}, path=f)
    assert c.llm.model == "from-flag" and c.scene == "bananas"


def test_base_url_alone_selects_openai_and_openai_key_is_a_fallback_only():
    c = cfg(env={"SKILLCOMPOSER_BASE_URL": "http://127.0.0.1:9/v1"})
    assert c.llm.backend == "openai" and c.llm.api_key is None
    c = cfg(env={"OPENAI_API_KEY": "sk-test"})
    assert c.llm.backend == "offline"  # a key lying around never switches to a paid API
    c = cfg({"llm": "openai", "model": "m"}, env={"OPENAI_API_KEY": "sk-test"})
    assert c.llm.api_key == "sk-test"
    c = cfg({"llm": "openai", "model": "m"}, env={"OPENAI_API_KEY": "sk-a", "SKILLCOMPOSER_API_KEY": "sk-b"})
    assert c.llm.api_key == "sk-b"


def test_api_key_never_in_repr():
    s = LLMSettings(backend="openai", api_key="sk-secret-123")
    assert "sk-secret" not in repr(s) and "***" in repr(s)
    c = cfg({"llm": "openai", "model": "m"}, env={"SKILLCOMPOSER_API_KEY": "sk-secret-123"})
    assert "sk-secret" not in repr(c)


def test_openai_without_endpoint_or_key_names_the_fix():
    with pytest.raises(ConfigError, match="no LLM configured: set SKILLCOMPOSER_BASE_URL.*--llm offline"):
        cfg({"llm": "openai"})


@pytest.mark.parametrize("flags, env, msg", [
    ({"llm": "gpt"}, {}, "unknown LLM backend 'gpt'"),
    ({"scene": "kitchen"}, {}, "unknown scene 'kitchen'"),
    ({"variant": "everything"}, {}, "unknown variant 'everything'"),
    ({"base_url": "127.0.0.1:8080"}, {}, "must start with http"),
    ({"max_attempts": 0}, {}, "max_attempts = 0 is out of range"),
    ({"timeout": "soon"}, {}, "llm.timeout must be a float"),
])
def test_bad_settings_have_clear_messages(flags, env, msg):
    with pytest.raises(ConfigError, match=msg):
        cfg(flags, env)


def test_config_file_errors(tmp_path):
    with pytest.raises(ConfigError, match="does not exist"):
        cfg(path=tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("llm: [1, 2\n")
    with pytest.raises(ConfigError, match="not valid YAML"):
        cfg(path=bad)
    typo = tmp_path / "typo.yaml"
    typo.write_text("llm: {modle: x}\n")
    with pytest.raises(ConfigError, match="unknown llm key.*modle"):
        cfg(path=typo)
    top = tmp_path / "top.yaml"
    top.write_text("colour: blue\n")
    with pytest.raises(ConfigError, match="unknown key.*colour"):
        cfg(path=top)


def test_variants_map_to_evaluator_and_learning():
    assert VARIANTS == {"coder": (False, False), "coder+eval": (True, False), "coder+stitch": (False, True),
                        "full": (True, True)}
    for name in VARIANTS:
        loop = apply_variant(LoopSettings(), name)
        assert loop.variant == name and loop.dry_run
    c = cfg({"variant": "coder+stitch", "dry_run": False})
    assert (c.loop.evaluator, c.loop.learning, c.loop.dry_run) == (False, True, False)


def test_loop_settings_from_file(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("loop: {max_attempts: 3, dry_run: 'off'}\nvariant: coder\n")
    c = cfg(path=f)
    assert (c.loop.max_attempts, c.loop.dry_run, c.loop.variant) == (3, False, "coder")


def test_evaluator_policy_lenient_for_users_strict_for_the_benchmark(tmp_path):
    import argparse

    from skillcomposer.bench.cli import _flags
    from skillcomposer.config import add_llm_arguments, config_from_args

    assert cfg().loop.evaluator_policy == "lenient"
    assert cfg({"evaluator_policy": "strict"}).loop.evaluator_policy == "strict"
    f = tmp_path / "c.yaml"
    f.write_text("loop: {evaluator_policy: strict}\n")
    assert cfg(path=f).loop.evaluator_policy == "strict"
    with pytest.raises(ConfigError, match="--evaluator 'sloppy'"):
        cfg({"evaluator_policy": "sloppy"})
    parser = argparse.ArgumentParser()
    add_llm_arguments(parser)
    assert config_from_args(parser.parse_args(["--evaluator", "strict"]), env={}).loop.evaluator_policy == "strict"
    assert _flags(parser.parse_args([]))["evaluator_policy"] == "strict"  # the paper's loop in the ablation
    assert _flags(parser.parse_args(["--evaluator", "lenient"]))["evaluator_policy"] == "lenient"


def test_a_db_path_that_cannot_be_a_library_file_is_a_config_error(tmp_path):
    # SQLite said only "unable to open database file", and only once the world was built
    with pytest.raises(ConfigError, match=f"the folder {tmp_path / 'no' / 'such'} does not exist"):
        cfg({"db": str(tmp_path / "no" / "such" / "lib.db")})
    with pytest.raises(ConfigError, match="is a folder: give a file"):
        cfg({"db": str(tmp_path)})
    cfg({"db": str(tmp_path / "lib.db")})  # a new file in a folder that exists is fine
    assert not (tmp_path / "lib.db").exists()  # checking it creates nothing


def test_a_scene_is_a_built_in_name_or_a_scene_file_that_exists(tmp_path):
    with pytest.raises(ConfigError, match=f"scene file {tmp_path / 'none.yaml'} does not exist"):
        cfg({"scene": str(tmp_path / "none.yaml")})
    with pytest.raises(ConfigError, match="or a scene file FILE.yaml"):
        cfg({"scene": "kitchen"})
    own = tmp_path / "mine.yaml"
    own.write_text("scene: mine\n")
    assert cfg({"scene": str(own)}).scene == str(own)  # its contents are checked when it is built
