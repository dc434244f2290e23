"""The campaign file: TOML read, validated and expanded into frame variants."""
from ._load import CampaignFile, load_campaign, validate
from ._plausible import ImplausibleValueWarning, implausible_values
from ._schema import (AnalysisSpec, Campaign, DampingSpec, FrameSpec, Member, OutputSpec, ProcessingSpec,
                      RecordSpec, ScaleSpec, Section)

__all__ = [
    "CampaignFile", "load_campaign", "validate", "ImplausibleValueWarning", "implausible_values", "AnalysisSpec",
    "Campaign", "DampingSpec", "FrameSpec", "Member", "OutputSpec", "ProcessingSpec", "RecordSpec", "ScaleSpec",
    "Section",
]
