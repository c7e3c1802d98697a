"""Intent handlers: functions of the planning context (context.py), one per thing a clause can ask for; plan.py
picks one by the clause's verb."""
