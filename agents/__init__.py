"""Training, evaluation and the shipped models; imported as ``artic_agents`` (see ``artic_env._paths``)."""
