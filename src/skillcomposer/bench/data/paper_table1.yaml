# Success rates of the SkillComposer paper's Table 1 ("Summary of ablation experiments for each prompt
# category", label tab:ablation_results in ../shared/paper/skillcomposer-paper.tex): mean ± sd per category,
# five runs per system and environment, success judged by hand in the original work.
source: 'SkillComposer paper, Table 1 (tab:ablation_results), Success Rate column'
success:
  Object Manipulation:
    coder: [1.00, 0.00]
    coder+eval: [0.96, 0.09]
    coder+stitch: [1.00, 0.00]
    full: [0.96, 0.09]
  Spatial Reasoning:
    coder: [0.24, 0.43]
    coder+eval: [0.76, 0.43]
    coder+stitch: [0.24, 0.43]
    full: [0.40, 0.42]
  Multi-Step Actions:
    coder: [0.32, 0.27]
    coder+eval: [1.00, 0.00]
    coder+stitch: [0.32, 0.23]
    full: [0.96, 0.09]
  Goal Planning:
    coder: [0.08, 0.18]
    coder+eval: [0.68, 0.39]
    coder+stitch: [0.00, 0.00]
    full: [0.76, 0.33]
  Human-Robot Interaction:
    coder: [0.14, 0.19]
    coder+eval: [0.94, 0.13]
    coder+stitch: [0.16, 0.18]
    full: [0.86, 0.23]
  Multi-Step Human-Robot Interaction:
    coder: [0.02, 0.06]
    coder+eval: [0.98, 0.06]
    coder+stitch: [0.04, 0.08]
    full: [1.00, 0.00]
