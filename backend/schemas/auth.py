"""Users, login tokens and API tokens."""

from __future__ import annotations

from datetime import datetime
from typing import Annotated

from pydantic import AfterValidator, BaseModel, ConfigDict, Field

from backend import passwords
from backend.models import Role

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


class UserCreate(UserBase):
    """A new user with their initial password."""

    password: NewPassword


class UserUpdate(BaseModel):
    """Changes to a user; absent fields stay as they are."""

    full_name: str | None = Field(default=None, max_length=255)
    role: Role | None = None
    is_active: bool | None = None
    password: NewPassword | None = None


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


class ApiTokenCreate(ApiTokenBase):
    """A token to make, valid this many days."""

    expires_in_days: int = Field(default=90, ge=1, le=API_TOKEN_DAYS_MAX)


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
