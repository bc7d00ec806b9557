"""Pipeline stages, one module each (tba/stages/NAME.py), each declaring itself as `SPEC`, a
tba.stages.stage.Stage that tba/pipeline.py runs.

STAGES is the one list of them, in pipeline order, with the stages whose results (and so cache
keys) each may consume: a stage's `inputs(cfg)` names some of these, and the runner refuses
any other. It is data, not read off the modules, so that the graph is known (validation reads
it before any work) without importing every stage and the libraries each one pulls in.
"""

STAGES = {
    "babble": (),
    "features": ("babble",),
    "body": ("features", "babble"),
    "tools": ("body", "babble"),
    "rungs": ("babble",),  # the forward-model ladder's image-free rungs, shared by every body
    "ladder": ("rungs", "tools", "babble"),
    "generate": ("tools", "babble"),
    "goal_image": ("tools", "babble"),  # `stage=generate goal_image=PATH`: one goal image of the user's
    "evaluate": ("generate", "ladder"),
    "report": (),  # reads MLflow, not the cache
}
# goal_image is what `stage=generate goal_image=PATH` runs (tba/pipeline.py `requested`): no
# one names it; every other stage is a value of `stage=`
NAMED = tuple(s for s in STAGES if s != "goal_image")


def closure(stage: str) -> tuple[str, ...]:
    """`stage` and every stage it consumes, directly or through another, in pipeline order."""
    seen, todo = {stage}, [stage]
    while todo:
        for s in STAGES[todo.pop()]:
            if s not in seen:
                seen.add(s)
                todo.append(s)
    return tuple(s for s in STAGES if s in seen)
