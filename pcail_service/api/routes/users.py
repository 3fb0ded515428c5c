"""User management, for admins."""

from __future__ import annotations

from fastapi import APIRouter, HTTPException, status

from pcail_service import crud, crud_tokens
from pcail_service.deps import Admin, Id, Limit, Offset, SessionDep
from pcail_service.models import Role, User
from pcail_service.schemas.auth import UserCreate, UserPublic, UserUpdate
from pcail_service.schemas.common import Page
from pcail_service.security import hash_password

router = APIRouter(prefix="/users", tags=["users"])


@router.get("", response_model=Page[UserPublic])
def list_users(
    session: SessionDep, _: Admin, offset: Offset = 0, limit: Limit = 100
) -> Page[UserPublic]:
    """Every user, in the order they were made."""
    rows, count = crud.users(session, offset, limit)
    return Page(data=[UserPublic.model_validate(u) for u in rows], count=count)


@router.post("", response_model=UserPublic, status_code=status.HTTP_201_CREATED)
def create_user(body: UserCreate, session: SessionDep, _: Admin) -> User:
    """Add a user with a role and an initial password, which they must replace
    at first sign-in unless ``must_change_password`` is false."""
    if crud.user_with_email(session, body.email):
        raise HTTPException(status.HTTP_409_CONFLICT, f"{body.email} already exists")
    user = User(
        email=body.email,
        full_name=body.full_name,
        role=body.role.value,
        password_hash=hash_password(body.password),
        must_change_password=body.must_change_password,
    )
    session.add(user)
    session.commit()
    return user


@router.patch("/{user_id}", response_model=UserPublic)
def update_user(
    user_id: Id, body: UserUpdate, session: SessionDep, admin: Admin
) -> User:
    """Change a user's name, role, password or whether they may log in.

    A new password or a deactivation revokes every token of the user. A
    password an admin sets for someone else must be changed at their next
    sign-in (unless ``must_change_password`` is false).
    """
    user = session.get(User, user_id)
    if user is None:
        raise HTTPException(status.HTTP_404_NOT_FOUND, f"no user {user_id}")
    demotes = body.role not in (None, Role.admin) or body.is_active is False
    if user.id == admin.id and demotes:
        raise HTTPException(
            status.HTTP_409_CONFLICT, "an admin cannot demote or deactivate themselves"
        )
    if body.full_name is not None:
        user.full_name = body.full_name
    if body.role is not None:
        user.role = body.role.value
    if body.is_active is not None:
        user.is_active = body.is_active
    if body.password is not None:
        user.password_hash = hash_password(body.password)
        user.must_change_password = user.id != admin.id
    if body.must_change_password is not None:
        user.must_change_password = body.must_change_password
    if body.password is not None or body.is_active is False:
        crud_tokens.revoke_all(session, user.id)
    session.commit()
    return user
