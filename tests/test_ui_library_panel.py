from ui_fakes import fake_macro

from skillcomposer.ui import library_panel


def test_empty_library_explains_how_skills_appear():
    assert "No learned skills yet" in library_panel.library_html([], {})


def test_card_shows_name_description_params_body_and_uses():
    html = library_panel.library_html([fake_macro()], {"stack_on": 3}, new={"stack_on"})
    assert 'data-skill="stack_on"' in html and "Put one object on another." in html
    assert "<code>a</code>: string" in html and "grasp_object(name=⟨a⟩)" in html
    assert "used 3 times" in html and "sc-new" in html


def test_model_text_in_descriptions_is_escaped():
    html = library_panel.library_html([fake_macro("x", '<img src=x onerror=alert(1)>')], {})
    assert "<img" not in html and "&lt;img" in html


def test_used_once():
    assert "used once" in library_panel.skill_html(fake_macro(), 1)
