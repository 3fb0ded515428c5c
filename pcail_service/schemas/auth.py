"""Users, login tokens and API tokens."""

from __future__ import annotations

from datetime import datetime
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field, field_validator

from pcail_service import passwords
from pcail_service.models import Role

API_TOKEN_DAYS_MAX = 365
"""Longest API token lifetime the schema allows (``PCAIL_API_TOKEN_DAYS_MAX``
may lower it further)."""


def _strong(password: str) -> str:
    passwords.check(password)
    return password


Email = Field(pattern=r"^[^@\s]+@[^@\s]+$", max_length=255)
NewPassword = Annotated[
    str,
    Field(
        min_length=passwords.MIN_LENGTH,
        max_length=passwords.MAX_LENGTH,
        description=f"At least {passwords.MIN_LENGTH} characters, not a common "
        "password.",
    ),
    AfterValidator(_strong),
]


class UserBase(BaseModel):
    """What identifies a user and what they may do."""

    email: Annotated[str, AfterValidator(str.lower)] = Email
    full_name: str = Field(default="", max_length=255)
    role: Role = Role.researcher


MUST_CHANGE = (
    "The user must replace the password at first sign-in (default: an admin set "
    "it, so an admin knows it); false only for accounts handed over otherwise."
)


class UserCreate(UserBase):
    """A new user with their initial password (to be changed at first sign-in)."""

    password: NewPassword
    must_change_password: bool = Field(default=True, description=MUST_CHANGE)


class UserUpdate(BaseModel):
    """Changes to a user; absent fields stay as they are."""

    full_name: str | None = Field(default=None, max_length=255)
    role: Role | None = None
    is_active: bool | None = None
    password: NewPassword | None = None
    must_change_password: bool | None = Field(
        default=None,
        description=MUST_CHANGE + " Set when a password is given and this is absent.",
    )


class UserPublic(UserBase):
    """A user as the API shows them (never the password hash)."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    is_active: bool
    must_change_password: bool = False
    created_at: datetime


class LoginToken(BaseModel):
    """The bearer token a login returns (OAuth2 password flow)."""

    access_token: str
    token_type: str = "bearer"
    expires_at: datetime
    must_change_password: bool = False


class SessionPublic(BaseModel):
    """A browser session just opened (its token is in an HttpOnly cookie)."""

    user: UserPublic
    expires_at: datetime
    csrf_token: str = Field(
        description="Send as X-CSRF-Token with every write (also in the pcail_csrf "
        "cookie)."
    )


class PasswordChange(BaseModel):
    """The caller's current password and the new one."""

    current_password: str = Field(max_length=passwords.MAX_LENGTH)
    new_password: NewPassword


class ApiTokenBase(BaseModel):
    """A named token for scripts."""

    name: str = Field(min_length=1, max_length=100)


SESSION_TOKEN_NAMES = frozenset({"login", "browser"})
"""Names of the tokens sign-ins make; an API token may not take them."""


class ApiTokenCreate(ApiTokenBase):
    """A token to make, valid this many days.

    It may not outlive the token that makes it unless ``current_password``
    is sent (or the operator allows it, ``PCAIL_API_TOKENS_OUTLIVE_CREATOR``).
    """

    expires_in_days: int = Field(default=90, ge=1, le=API_TOKEN_DAYS_MAX)
    current_password: str | None = Field(
        default=None,
        max_length=passwords.MAX_LENGTH,
        description="The caller's password: needed for a token that outlives "
        "the one making it (a 12-hour session, say).",
    )

    @field_validator("name")
    @classmethod
    def _not_a_session_name(cls, value: str) -> str:
        if value.strip().lower() in SESSION_TOKEN_NAMES:
            raise ValueError(
                f"{value.strip()!r} is reserved for sign-in sessions; pick another name"
            )
        return value


class ApiTokenPublic(ApiTokenBase):
    """A token as listed: its first characters, never its secret."""

    model_config = ConfigDict(from_attributes=True)

    id: int
    prefix: str
    created_at: datetime
    expires_at: datetime
    revoked_at: datetime | None


class ApiTokenSecret(ApiTokenPublic):
    """A token just made: the only time its secret is shown."""

    token: str
